// silt: the command line. Wires scene -> world -> frames -> files; nothing
// below app/ knows about terminals or flags.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "silt/api/simulation.h"
#include "silt/app/bench.h"
#include "silt/app/progress.h"
#include "silt/app/thread_policy.h"
#include "silt/boundary/mesh.h"
#include "silt/io/checkpoint.h"
#include "silt/render/render_run.h"
#include "silt/scene/scene_parser.h"
#include "silt/scene/scene_schema.h"
#include "silt/sim/step.h"
#include "silt/version.h"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitSimulationFailed = 3;

struct CliRunOptions {
  std::string sceneFile;
  std::string outputDir;
  std::string resumeDir;
  int threads = 0;
  std::vector<std::string> sets;
  double endTime = -1;
  bool quiet = false;
  bool noPreview = false;
};

constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it

// Set by SIGINT/SIGTERM, read between steps. A signal handler may only touch
// a volatile sig_atomic_t, hence this one piece of global state.
volatile std::sig_atomic_t gStopSignal = 0;
extern "C" void onStopSignal(int signal) { gStopSignal = signal; }

int runCommand(const CliRunOptions& o) {
  using namespace silt;
  std::vector<std::string> overrides = o.sets;
  if (o.endTime >= 0) overrides.push_back("simulation.endTime=" + std::to_string(o.endTime));
  const bool resuming = !o.resumeDir.empty();
  if (resuming == !o.sceneFile.empty()) {
    std::fprintf(stderr, "silt: error: give either a scene file or --resume DIR\n");
    return kExitBadInput;
  }
  const std::string dir = resuming ? o.resumeDir
                          : !o.outputDir.empty()
                              ? o.outputDir
                              : "output/" + std::filesystem::path(o.sceneFile).stem().string();
  const std::string source = resuming ? dir + "/run.json" : o.sceneFile;

  // Everything that can reject the input happens before the first file is written.
  std::optional<Simulation> built;
  try {
    built.emplace(resuming ? Simulation::resume(dir, overrides) : Simulation::fromFile(o.sceneFile, overrides));
  } catch (const SceneError& e) {
    std::fprintf(stderr, "silt: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const MeshError& e) {
    std::fprintf(stderr, "silt: error: %s (mesh of scene %s)\n", e.what(), source.c_str());
    return kExitBadInput;
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "silt: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silt: error: %s: %s\n", source.c_str(), e.what());
    return kExitBadInput;
  }
  Simulation& sim = *built;
  sim.setThreads(o.threads);
  const FrameSchedule schedule = sim.schedule();
  const World& world = sim.world();
  if (!o.quiet)
    std::fprintf(stderr, "silt %s: %s -> %s: %zu particles, %zu boundary samples, c = %.3g m/s, %d frames, %d threads%s\n",
                 kVersion, source.c_str(), dir.c_str(), world.particles.size(), world.boundary.size(),
                 double(world.params.speedOfSound), schedule.frameCount(), sim.threads(),
                 resuming ? (", resumed at t = " + std::to_string(world.time) + " s").c_str() : "");
  if (!o.quiet && world.scene.simulation.pressureSolver == "dfsph")
    std::fprintf(stderr,
                 "silt: warning: simulation.pressureSolver \"dfsph\" is experimental: a tank at rest does not settle "
                 "yet (docs/model.md, \"Pressure solvers\")\n");
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  try {
    ProgressReporter progress(o.quiet);
    const double startTime = world.time;
    const std::uint64_t particleStepsBefore = world.particleSteps;
    silt::RunOptions run;
    run.preview = !o.noPreview;
    run.stop = [] { return gStopSignal != 0; };
    run.onFrame = [&](const World& w, int frame, double wall) {
      progress.update({w.time, schedule.endTime, startTime, frame, schedule.frameCount(), (unsigned long long)w.steps,
                       w.lastTimeStep, w.particles.size(),
                       wall > 0 ? double(w.particleSteps - particleStepsBefore) / wall : 0.0, wall});
    };
    const RunSummary done = sim.run(dir, run);
    progress.finish();
    if (!done.finished) {
      std::fprintf(stderr, "silt: stopped by signal %d at t = %.6g s; checkpoint %s. Continue with: silt run --resume %s\n",
                   int(gStopSignal), world.time, done.checkpointPath.c_str(), dir.c_str());
      return kExitInterrupted;
    }
    if (!o.quiet)
      std::fprintf(stderr, "done: %llu steps in %s, %.2f M particle-steps/s; %s\n", (unsigned long long)world.steps,
                   formatDuration(done.wallSeconds).c_str(),
                   done.wallSeconds > 0 ? 1e-6 * double(done.particleSteps) / done.wallSeconds : 0.0,
                   describeStageSplit(world.times).c_str());
    if (!o.quiet && done.meshedFrames > 0)
      std::fprintf(stderr, "surfaces: %d frames, %.2f s meshing per frame\n", done.meshedFrames,
                   done.meshingSeconds / done.meshedFrames);
    if (!o.quiet && !done.previewPath.empty())
      std::fprintf(stderr, "preview: %s (%.2f s; silt render %s for every frame)\n", done.previewPath.c_str(),
                   done.previewSeconds, dir.c_str());
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "\nsilt: simulation failed: %s\n", e.what());
    if (std::filesystem::exists(dir + "/checkpoint.silt"))
      std::fprintf(stderr, "silt: the last good checkpoint is %s/checkpoint.silt\n", dir.c_str());
    return kExitSimulationFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nsilt: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  silt::preferShortSpinning(argv);
  CLI::App app{"silt: water and sand in one SPH simulation (Lenaerts & Dutre 2009 and beyond).\n"
               "Docs: docs/scene-format.md, docs/model.md. Exit codes: 0 ok, 2 bad input, 3 the physics failed."};
  app.set_version_flag("--version", std::string("silt ") + silt::kVersion + " (" + silt::kGitRevision + ")");
  app.require_subcommand(1);

  CliRunOptions run;
  CLI::App* runApp = app.add_subcommand("run", "Simulate a scene and write frames, stats.jsonl and run.json");
  runApp->add_option("scene", run.sceneFile, "Scene file (JSON, see docs/scene-format.md)");
  runApp->add_option("--resume", run.resumeDir,
                     "Continue the stopped run in this output folder from its checkpoint.silt (no scene file)");
  runApp->add_option("-o,--output", run.outputDir, "Output folder (default: output/<scene name>)");
  runApp->add_option("--threads", run.threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  runApp->add_option("--set", run.sets,
                     "Override a scene value, e.g. --set simulation.particleSpacing=0.01 --set bodies.0.velocity=[1,0,0]")
      ->take_all();
  runApp->add_option("--end", run.endTime, "Simulated end time in s (same as --set simulation.endTime=T)")
      ->check(CLI::NonNegativeNumber);
  runApp->add_flag("-q,--quiet", run.quiet, "No progress output");
  runApp->add_flag("--no-preview", run.noPreview, "Do not render preview.png of the last frame at the end");

  silt::RenderOptions render;
  CLI::App* renderApp = app.add_subcommand(
      "render", "Render a run's frames to DIR/render/frame_NNNNNN.png (preview: built in; final: POV-Ray)");
  renderApp->add_option("dir", render.runDir, "Output folder of a silt run (with run.json and particles_*.ply)")
      ->required();
  renderApp->add_option("--camera", render.camera,
                        "Camera as JSON, e.g. '{\"position\": [0.5, 0.4, 0.8], \"lookAt\": [0, 0.05, 0], \"fov\": 40}' "
                        "(default: the scene's \"camera\", else framed on the scene)");
  renderApp->add_option("--quality", render.quality, "preview (built-in splatting, about a second a frame) or final (POV-Ray)")
      ->check(CLI::IsMember({"preview", "final"}));
  renderApp->add_flag("--video", render.video, "Also assemble render/video.mp4 with ffmpeg (at the scene's fps)");
  renderApp->add_option("--width", render.width, "Image width in pixels")->check(CLI::Range(16, 8192));
  renderApp->add_option("--height", render.height, "Image height in pixels")->check(CLI::Range(16, 8192));
  renderApp->add_option("--frames", render.frames, "Frames to render: A:B, A:, :B, N or last (default: all)");
  renderApp->add_flag("-q,--quiet", render.quiet, "No progress output");

  silt::SurfaceOptions surface;
  CLI::App* surfaceApp = app.add_subcommand(
      "surface", "Mesh a run's frames: surface_{water,sand}_NNNNNN.ply, levelset_NNNNNN.vdb, grains_NNNNNN.ply");
  surfaceApp->add_option("dir", surface.runDir, "Output folder of a silt run")->required();
  surfaceApp->add_option("--frames", surface.frames, "Frames to mesh: A:B, A:, :B, N or last (default: all)");
  surfaceApp->add_option("--voxel", surface.voxel, "Voxel size in m (default: the scene's output.surfaceVoxel, 0 = dx/2)")
      ->check(CLI::NonNegativeNumber);
  surfaceApp->add_option("--smoothing", surface.smoothing, "Gaussian smoothing passes of the colour field (default: the scene's output.surfaceSmoothing, 1)")
      ->check(CLI::Range(0, 20));
  surfaceApp->add_flag("--obj", surface.obj, "Also write the meshes as OBJ");
  surfaceApp->add_flag("-q,--quiet", surface.quiet, "No progress output");

  silt::BenchOptions bench;
  CLI::App* benchApp = app.add_subcommand(
      "bench", "Time a real shot as silt run runs it (a dam break, or --scene), per stage, output included");
  benchApp->add_option("--particles", bench.particles, "Water particles in the dam break (or the --block)")
      ->check(CLI::Range(1000, 50000000));
  benchApp->add_option("--threads", bench.threads, "Thread counts to measure, e.g. --threads 1 2")->take_all();
  benchApp->add_option("--json", bench.jsonFile, "Also write the results to this JSON file");
  benchApp->add_option("--scene", bench.sceneFile, "Time a segment of this scene instead of the dam break");
  benchApp->add_option("--set", bench.sets, "Override a scene value (of the dam break or --scene), as for run")->take_all();
  benchApp->add_option("--from", bench.from, "Simulated seconds run untimed first")->check(CLI::NonNegativeNumber);
  benchApp->add_option("--segment", bench.segment, "Simulated seconds timed, up to the last frame time in them (default 2/30)")
      ->check(CLI::PositiveNumber);
  benchApp->add_option("-o,--output", bench.outputDir,
                       "Keep the timed segment's frames, stats.jsonl and checkpoints here (default: a temporary "
                       "folder, removed after)");
  benchApp->add_flag("--block", bench.block,
                     "Instead: full steps of a water block at rest in a closed tank, no output (--steps, --warmup)");
  benchApp->add_option("--steps", bench.steps, "With --block: timed steps")->check(CLI::Range(1, 100000));
  benchApp->add_option("--warmup", bench.warmupSteps, "With --block: untimed steps first")
      ->check(CLI::Range(0, 100000));

  bool keysMarkdown = false;
  CLI::App* keysApp = app.add_subcommand("keys", "Print the scene keys as docs/scene-format.md's tables");
  keysApp->add_flag("--markdown", keysMarkdown, "Markdown tables (the default and only format)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (*runApp) return runCommand(run);
  if (*keysApp) {
    std::printf("## simulation\n%s\n## materials\n%s\n## bodies\n%s\n## shapes: box\n%s\n## shapes: sphere\n%s\n"
                "## shapes: plane\n%s\n## shapes: mesh\n%s\n## emitters: jet\n%s\n## emitters: rain\n%s\n"
                "## boundaries\n%s\n## output\n%s\n## camera\n%s",
                silt::markdownKeyTable(silt::simulationKeys()).c_str(),
                silt::markdownKeyTable(silt::materialKeys()).c_str(), silt::markdownKeyTable(silt::bodyKeys()).c_str(),
                silt::markdownKeyTable(silt::boxKeys()).c_str(), silt::markdownKeyTable(silt::sphereKeys()).c_str(),
                silt::markdownKeyTable(silt::planeKeys()).c_str(), silt::markdownKeyTable(silt::meshKeys()).c_str(),
                silt::markdownKeyTable(silt::jetKeys()).c_str(), silt::markdownKeyTable(silt::rainKeys()).c_str(),
                silt::markdownKeyTable(silt::boundaryKeys()).c_str(), silt::markdownKeyTable(silt::outputKeys()).c_str(),
                silt::markdownKeyTable(silt::cameraKeys()).c_str());
    return 0;
  }
  if (*renderApp || *surfaceApp) {
    try {
      return *renderApp ? silt::renderRun(render) : silt::surfaceRun(surface);
    } catch (const silt::SceneError& e) {
      std::fprintf(stderr, "silt: error: %s\n", e.what());
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "silt: error: %s\n", e.what());
      return kExitBadInput;
    }
  }
  if (*benchApp) {
    try {
      return silt::runBench(bench);
    } catch (const silt::SceneError& e) {
      std::fprintf(stderr, "silt: error: %s\n", e.what());
      return kExitBadInput;
    } catch (const silt::MeshError& e) {
      std::fprintf(stderr, "silt: error: %s (mesh of scene %s)\n", e.what(), bench.sceneFile.c_str());
      return kExitBadInput;
    } catch (const silt::SimulationError& e) {
      std::fprintf(stderr, "silt: simulation failed: %s\n", e.what());
      return kExitSimulationFailed;
    }
  }
  return 0;
}

// silt: the command line. Wires scene -> world -> frames -> files; nothing
// below app/ knows about terminals or flags.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "silt/app/bench.h"
#include "silt/app/progress.h"
#include "silt/boundary/mesh.h"
#include "silt/io/atomic_file.h"
#include "silt/io/checkpoint.h"
#include "silt/io/frame.h"
#include "silt/io/frame_reader.h"
#include "silt/render/render_run.h"
#include "silt/io/output_directory.h"
#include "silt/scene/scene_parser.h"
#include "silt/sim/run.h"
#include "silt/sim/step.h"
#include "silt/version.h"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitSimulationFailed = 3;

struct RunOptions {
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

int runCommand(const RunOptions& o) {
  using namespace silt;
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const int threads = omp_get_max_threads();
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
  const std::string checkpointPath = dir + "/checkpoint.silt";

  // Everything that can reject the input happens before the first file is written.
  World world;
  int firstFrame = 0;
  try {
    if (resuming) {
      // The resolved scene of the stopped run, and its evolving state.
      world = buildWorld(loadRunScene(dir + "/run.json", overrides));
      firstFrame = readCheckpoint(checkpointPath, world) + 1;
    } else {
      world = buildWorld(loadScene(o.sceneFile, overrides));
    }
  } catch (const SceneError& e) {
    std::fprintf(stderr, "silt: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const MeshError& e) {
    std::fprintf(stderr, "silt: error: %s (mesh of scene %s)\n", e.what(),
                 resuming ? (dir + "/run.json").c_str() : o.sceneFile.c_str());
    return kExitBadInput;
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "silt: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silt: error: %s: %s\n", resuming ? dir.c_str() : o.sceneFile.c_str(), e.what());
    return kExitBadInput;
  }
  const FrameSchedule schedule{world.scene.output.fps, world.scene.simulation.endTime};
  const int checkpointEvery = world.scene.output.checkpointEvery;
  if (!o.quiet)
    std::fprintf(stderr, "silt %s: %s -> %s: %zu particles, %zu boundary samples, c = %.3g m/s, %d frames, %d threads%s\n",
                 kVersion, resuming ? (dir + "/run.json").c_str() : o.sceneFile.c_str(), dir.c_str(),
                 world.particles.size(), world.boundary.size(), double(world.params.speedOfSound),
                 schedule.frameCount(), threads,
                 resuming ? (", resumed at t = " + std::to_string(world.time) + " s").c_str() : "");
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  int lastFrame = firstFrame - 1;
  try {
    OutputDirectory out(dir, world.scene.output.formats, resuming ? firstFrame : 0, schedule.fps);
    if (!resuming) out.writeRunInfo(world, threads);
    ProgressReporter progress(o.quiet);
    const VisualScene visual = makeVisualScene(world.scene);
    // The automatic camera frames frame 0 (as `silt render` does), read back when resuming.
    Vec3d viewLo = world.scene.domainMin, viewHi = world.scene.domainMax;
    bool framed = false;
    if (resuming && std::filesystem::exists(dir + "/particles_000000.ply")) {
      try {
        framingBounds(visual, readPlyFrame(dir + "/particles_000000.ply"), viewLo, viewHi);
        framed = true;
      } catch (const std::exception&) {
      }
    }
    double meshingSeconds = 0;
    int meshedFrames = 0;
    const double start = omp_get_wtime(), startTime = world.time;
    const std::uint64_t particleStepsBefore = world.particleSteps;
    const bool finished = runFrames(
        world, schedule,
        [&](const World& w, int frame) {
          const double wall = omp_get_wtime() - start;
          out.writeFrame(w, frame, wall);
          if (!framed || w.scene.output.surfaces) {
            const Frame f = collectFrame(w, frame);
            if (!framed) framingBounds(visual, f, viewLo, viewHi);
            framed = true;
            if (w.scene.output.surfaces) {
              meshingSeconds += writeFrameSurfaces(visual, f, dir);
              ++meshedFrames;
            }
          }
          lastFrame = frame;
          if (checkpointEvery > 0 && frame > 0 && frame % checkpointEvery == 0) writeCheckpoint(w, frame, checkpointPath);
          progress.update({w.time, schedule.endTime, startTime, frame, schedule.frameCount(), (unsigned long long)w.steps,
                           w.lastTimeStep, w.particles.size(),
                           wall > 0 ? double(w.particleSteps - particleStepsBefore) / wall : 0.0, wall});
        },
        firstFrame, [] { return gStopSignal != 0; });
    progress.finish();
    if (!finished) {
      writeCheckpoint(world, lastFrame, checkpointPath);
      std::fprintf(stderr, "silt: stopped by signal %d at t = %.6g s; checkpoint %s. Continue with: silt run --resume %s\n",
                   int(gStopSignal), world.time, checkpointPath.c_str(), dir.c_str());
      return kExitInterrupted;
    }
    const double wall = omp_get_wtime() - start;
    if (!o.quiet)
      std::fprintf(stderr, "done: %llu steps in %s, %.2f M particle-steps/s; %s\n", (unsigned long long)world.steps,
                   formatDuration(wall).c_str(),
                   wall > 0 ? 1e-6 * double(world.particleSteps - particleStepsBefore) / wall : 0.0,
                   describeStageSplit(world.times).c_str());
    if (!o.quiet && meshedFrames > 0)
      std::fprintf(stderr, "surfaces: %d frames, %.2f s meshing per frame\n", meshedFrames, meshingSeconds / meshedFrames);
    if (world.scene.output.preview && !o.noPreview) {
      const double renderStart = omp_get_wtime();
      const Camera camera = makeCamera(world.scene.camera, viewLo, viewHi, 640, 480);
      writeFileAtomically(dir + "/preview.png",
                          encodePng(renderPreviewFrame(visual, camera, collectFrame(world, lastFrame))));
      if (!o.quiet)
        std::fprintf(stderr, "preview: %s/preview.png (%.2f s; silt render %s for every frame)\n", dir.c_str(),
                     omp_get_wtime() - renderStart, dir.c_str());
    }
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "\nsilt: simulation failed: %s\n", e.what());
    if (std::filesystem::exists(checkpointPath))
      std::fprintf(stderr, "silt: the last good checkpoint is %s\n", checkpointPath.c_str());
    return kExitSimulationFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nsilt: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"silt: water and sand in one SPH simulation (Lenaerts & Dutre 2009 and beyond).\n"
               "Docs: docs/scene-format.md, docs/model.md. Exit codes: 0 ok, 2 bad input, 3 the physics failed."};
  app.set_version_flag("--version", std::string("silt ") + silt::kVersion + " (" + silt::kGitRevision + ")");
  app.require_subcommand(1);

  RunOptions run;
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
  CLI::App* benchApp = app.add_subcommand("bench", "Measure WCSPH throughput (particle-steps per second) and the stage split");
  benchApp->add_option("--particles", bench.particles, "Particles in the water block")->check(CLI::Range(1000, 50000000));
  benchApp->add_option("--steps", bench.steps, "Timed steps")->check(CLI::Range(1, 100000));
  benchApp->add_option("--warmup", bench.warmupSteps, "Untimed steps first")->check(CLI::Range(0, 100000));
  benchApp->add_option("--threads", bench.threads, "Thread counts to measure, e.g. --threads 1 2")->take_all();
  benchApp->add_option("--json", bench.jsonFile, "Also write the results to this JSON file");
  benchApp->add_option("--scene", bench.sceneFile, "Time a segment of this scene instead of the water block");
  benchApp->add_option("--set", bench.sets, "Override a scene value (with --scene), as for run")->take_all();
  benchApp->add_option("--from", bench.from, "With --scene: simulated seconds run untimed first")
      ->check(CLI::NonNegativeNumber);
  benchApp->add_option("--segment", bench.segment, "With --scene: simulated seconds timed (default 0.2)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (*runApp) return runCommand(run);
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

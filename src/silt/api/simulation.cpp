#include "silt/api/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "silt/io/atomic_file.h"
#include "silt/io/checkpoint.h"
#include "silt/io/frame_reader.h"
#include "silt/io/output_directory.h"
#include "silt/io/stats.h"
#include "silt/render/render_run.h"
#include "silt/scene/scene_parser.h"
#include "silt/sim/step.h"

namespace silt {

Simulation::Simulation(const Scene& scene, bool settle) : world_(buildWorld(scene, settle)) {}

Simulation Simulation::fromFile(const std::string& file, const std::vector<std::string>& overrides) {
  return Simulation(loadScene(file, overrides));
}

Simulation Simulation::fromJson(const OrderedJson& document, const std::string& name,
                                const std::vector<std::string>& overrides) {
  OrderedJson copy = document;
  for (const auto& o : overrides) applyOverride(copy, o, name);
  return Simulation(parseScene(copy, name));
}

Simulation Simulation::resume(const std::string& runDir, const std::vector<std::string>& overrides) {
  // The resolved scene of the stopped run, then its evolving state.
  Simulation sim(loadRunScene(runDir + "/run.json", overrides), false);
  sim.nextFrame_ = readCheckpoint(runDir + "/checkpoint.silt", sim.world_) + 1;
  sim.resumed_ = true;
  return sim;
}

int Simulation::threads() const { return threads_ > 0 ? threads_ : omp_get_max_threads(); }

void Simulation::applyThreads() const {
  if (threads_ > 0) omp_set_num_threads(threads_);
}

bool Simulation::advanceTo(double t, const StopRequest& stop) {
  applyThreads();
  const double start = omp_get_wtime();
  const FrameSchedule s = schedule();
  bool reached = true;
  // The frame times strictly between now and t, each landed on exactly, as runFrames does.
  for (int k = int(std::floor(world_.time * s.fps + 1e-9)) + 1; reached && s.timeOf(k) < t; ++k)
    reached = silt::advanceTo(world_, s.timeOf(k), stop);
  if (reached) reached = silt::advanceTo(world_, t, stop);
  wallSeconds_ += omp_get_wtime() - start;
  return reached;
}

OrderedJson Simulation::stats() const { return frameStats(world_, frameIndexNow(), wallSeconds_); }

int Simulation::frameIndexNow() const { return int(std::lround(world_.time * schedule().fps)); }

Frame Simulation::frame() const { return collectFrame(world_, frameIndexNow()); }

void Simulation::writeFrame(const std::string& dir) const {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error(dir + ": cannot create the output folder: " + error.message());
  const Frame f = frame();
  for (const auto& format : world_.scene.output.formats)
    writeFileAtomically(dir + "/" + OutputDirectory::frameName(f.index, format),
                        format == "ply" ? encodePly(f) : encodeVtu(f));
}

void Simulation::writeCheckpoint(const std::string& path) const {
  // Tagged with the last frame time reached, so a resumed run writes the frames after it.
  silt::writeCheckpoint(world_, int(std::floor(world_.time * schedule().fps + 1e-9)), path);
}

RunSummary Simulation::run(const std::string& dir, const RunOptions& options) {
  applyThreads();
  RunSummary summary;
  summary.checkpointPath = dir + "/checkpoint.silt";
  const FrameSchedule frames = schedule();
  // A simulation advanced by hand before its first run writes the frames from
  // the first frame time not yet passed.
  if (!resumed_) nextFrame_ = std::max(nextFrame_, int(std::ceil(world_.time * frames.fps - 1e-9)));
  const int checkpointEvery = world_.scene.output.checkpointEvery;
  OutputDirectory out(dir, world_.scene.output.formats, resumed_ ? nextFrame_ : 0, frames.fps);
  if (!resumed_) out.writeRunInfo(world_, threads());
  const VisualScene visual = makeVisualScene(world_.scene);
  // The preview's automatic camera frames frame 0 and the last frame, as
  // `silt render` does; frame 0 is read back when resuming.
  std::optional<Frame> firstFrame;
  if (resumed_) {
    try {
      firstFrame = readPlyFrame(dir + "/particles_000000.ply");
    } catch (const std::exception&) {
      // No frame 0 to read back (a run without PLY frames): frame this process's first frame instead.
    }
  }
  const double start = omp_get_wtime();
  const std::uint64_t particleStepsBefore = world_.particleSteps;
  summary.lastFrame = nextFrame_ - 1;
  summary.finished = runFrames(
      world_, frames,
      [&](const World& w, int frame) {
        out.writeFrame(w, frame, omp_get_wtime() - start);
        if (!firstFrame || w.scene.output.surfaces) {
          Frame f = collectFrame(w, frame);
          if (w.scene.output.surfaces) {
            summary.meshingSeconds += writeFrameSurfaces(visual, f, dir);
            ++summary.meshedFrames;
          }
          if (!firstFrame) firstFrame = std::move(f);
        }
        summary.lastFrame = frame;
        if (checkpointEvery > 0 && frame > 0 && frame % checkpointEvery == 0)
          silt::writeCheckpoint(w, frame, summary.checkpointPath);
        if (options.onFrame) options.onFrame(w, frame, omp_get_wtime() - start);
      },
      nextFrame_, options.stop);
  nextFrame_ = summary.lastFrame + 1;
  summary.wallSeconds = omp_get_wtime() - start;
  wallSeconds_ += summary.wallSeconds;
  summary.particleSteps = world_.particleSteps - particleStepsBefore;
  if (!summary.finished) {
    // Between two frames: the checkpoint holds the state now, and a resumed
    // run writes the frames after the last one written.
    silt::writeCheckpoint(world_, summary.lastFrame, summary.checkpointPath);
    resumed_ = true;
    return summary;
  }
  if (world_.scene.output.preview && options.preview) {
    const double renderStart = omp_get_wtime();
    const Frame last = collectFrame(world_, summary.lastFrame);
    Vec3d lo, hi;
    framingBounds(visual, firstFrame ? *firstFrame : last, last, lo, hi);
    const Camera camera = makeCamera(world_.scene.camera, lo, hi, 640, 480);
    summary.previewPath = dir + "/preview.png";
    writeFileAtomically(summary.previewPath, encodePng(renderPreviewFrame(visual, camera, last)));
    summary.previewSeconds = omp_get_wtime() - renderStart;
  }
  return summary;
}

}  // namespace silt

#pragma once
// silt::Simulation, the library's front door: load a scene (a file, a JSON
// document or a stopped run), advance it, read its particle columns, and write
// what `silt run` writes. The command line (app/) and the Python module
// (python/) are thin shells over it; nothing here knows of terminals or flags.
//
// Floors: api/ sits on sim/ (the physics), io/ (frames, checkpoints) and
// render/ + surface/ (preview, meshes), so that none of those needs to know
// the others' use case.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "silt/io/frame.h"
#include "silt/sim/run.h"
#include "silt/sim/world.h"

namespace silt {

// Asked between two steps; true stops the simulation there, cleanly.
using StopRequest = std::function<bool()>;

struct RunOptions {
  bool preview = true;  // write preview.png at the end when the scene's output.preview asks for it
  StopRequest stop;     // asked between steps
  // Called after each frame's files are written, with the wall seconds since run() began.
  std::function<void(const World&, int frame, double wallSeconds)> onFrame;
};

// What run() did, for the caller's closing lines.
struct RunSummary {
  bool finished = false;  // false: stopped by `stop`, checkpoint.silt written
  int lastFrame = -1;
  double wallSeconds = 0;
  std::uint64_t particleSteps = 0;  // simulated in this call
  double meshingSeconds = 0;        // with output.surfaces
  int meshedFrames = 0;
  std::string checkpointPath;
  std::string previewPath;  // empty when no preview was written
  double previewSeconds = 0;
};

class Simulation {
 public:
  // Builds the world of a validated scene (settled for its
  // simulation.settleTime, unless settle is false). Throws SceneError or MeshError.
  explicit Simulation(const Scene& scene, bool settle = true);
  // A scene file (JSON); overrides are "path=value" strings as for `silt run --set`.
  static Simulation fromFile(const std::string& file, const std::vector<std::string>& overrides = {});
  // A scene document already in memory; name stands for the file in messages
  // and relative mesh paths resolve from the current folder.
  static Simulation fromJson(const OrderedJson& document, const std::string& name,
                             const std::vector<std::string>& overrides = {});
  // A stopped run: its run.json and checkpoint.silt. Throws SceneError,
  // MeshError or CheckpointError.
  static Simulation resume(const std::string& runDir, const std::vector<std::string>& overrides = {});

  Simulation(Simulation&&) = default;
  Simulation& operator=(Simulation&&) = default;

  const World& world() const { return world_; }
  const Scene& scene() const { return world_.scene; }
  double time() const { return world_.time; }
  FrameSchedule schedule() const { return {world_.scene.output.fps, world_.scene.simulation.endTime}; }
  // The frame `run` writes next: 0 for a new simulation, the checkpoint's + 1 when resumed.
  int nextFrame() const { return nextFrame_; }
  bool resumed() const { return resumed_; }

  // Worker threads for this simulation's steps; 0 keeps OpenMP's default.
  void setThreads(int threads) { threads_ = threads; }
  int threads() const;

  // Steps to time t (>= time()), landing on every frame time on the way as
  // `silt run` does, so that advancing in pieces that end on frame times
  // gives the same bits as advancing at once. False if stop said yes.
  bool advanceTo(double t, const StopRequest& stop = {});

  // The particle columns now, in stable-id order; its index is the frame
  // nearest to time().
  Frame frame() const;
  int frameIndexNow() const;
  // The statistics of the state now, as `run` writes them to a line of
  // stats.jsonl (io/stats.h): counts and mass per material, the water's
  // ledger, the solvers' reports. "frame" is frameIndexNow() and "wall" the
  // seconds this Simulation has spent in advanceTo and run.
  OrderedJson stats() const;
  // particles_NNNNNN.{ply,vtu} (the scene's output.formats) of the state now
  // into dir, created if missing; byte-identical to `silt run`'s frame NNNNNN.
  void writeFrame(const std::string& dir) const;
  // checkpoint.silt of the state now; `resume` continues from it with the
  // first frame after time().
  void writeCheckpoint(const std::string& path) const;

  // The `silt run` use case: writes dir/run.json (unless resumed), every frame
  // from nextFrame() (or from the first frame time not yet passed, for a
  // simulation advanced by hand) to the end with stats.jsonl, checkpoints every
  // output.checkpointEvery frames, surfaces when the scene asks, and
  // preview.png at the end. Stopped by options.stop, it writes
  // dir/checkpoint.silt and returns finished = false. Throws SimulationError
  // when the physics fails (the last good checkpoint stays).
  RunSummary run(const std::string& dir, const RunOptions& options = {});

 private:
  Simulation() = default;
  void applyThreads() const;

  World world_;
  int nextFrame_ = 0;
  bool resumed_ = false;
  int threads_ = 0;
  double wallSeconds_ = 0;
};

}  // namespace silt

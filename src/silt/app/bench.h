#pragma once
#include <string>
#include <vector>

namespace silt {

struct BenchOptions {
  int particles = 117649;  // the dam break's water (49^3), or the block's with `block`
  std::vector<int> threads{1, 2};
  std::string jsonFile;  // optional machine-readable result
  // A scene instead of the dam break (its own resolution and output).
  std::string sceneFile;
  std::vector<std::string> sets;
  double from = 0;         // simulated seconds run untimed first
  double segment = 2.0 / 30;  // simulated seconds timed, up to the last frame time in it
  std::string outputDir;   // where the timed segment's files go; empty: a temporary folder, removed after
  // The water block at rest in a closed tank: steps only, no output.
  bool block = false;
  int warmupSteps = 20;
  int steps = 50;
};

// The default: a real shot, as `silt run` runs it. A dam break of about
// `particles` particles in a tank open at the top, with PLY frames at 30 fps,
// stats.jsonl and checkpoints, through the same Simulation::run. Prints
// seconds per animation frame (1/30 s), particle-steps per second, the split
// per stage with "output" (the wall time the timed stages do not account
// for: frames, stats, checkpoints, and choosing each step's dt), and which limit chose the steps.
// With sceneFile: the same for a segment of that scene.
// With block: full steps (neighbours included) of a water block at rest, no output.
// Returns an exit code.
int runBench(const BenchOptions& options);

}  // namespace silt

#pragma once
#include <string>
#include <vector>

namespace silt {

struct BenchOptions {
  int particles = 100000;
  int warmupSteps = 20;
  int steps = 50;
  std::vector<int> threads{1, 2};
  std::string jsonFile;  // optional machine-readable result
  // Scene mode: time a segment of a scene instead of the water block.
  std::string sceneFile;
  std::vector<std::string> sets;
  double from = 0;        // simulated seconds run untimed first
  double segment = 0.2;   // simulated seconds timed
};

// Times full WCSPH steps (neighbours included) of a water block in a tank and
// prints particle-steps per second and the split per stage. Returns an exit code.
// With a scene: runs it untimed to `from`, then times `segment` seconds and
// prints seconds per animation frame (1/30 s), throughput and the split.
int runBench(const BenchOptions& options);

}  // namespace silt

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
};

// Times full WCSPH steps (neighbours included) of a water block in a tank and
// prints particle-steps per second and the split per stage. Returns an exit code.
int runBench(const BenchOptions& options);

}  // namespace silt

#pragma once
// Progress of a long run: a live line on a terminal, plain lines otherwise.
#include <cstdio>
#include <string>

namespace silt {

struct ProgressSample {
  double simTime, endTime;
  int frame, frameCount;
  unsigned long long steps;
  double dt;
  std::size_t particles;
  double particleStepsPerSecond;
  double wallSeconds;
};

class ProgressReporter {
 public:
  explicit ProgressReporter(bool quiet);
  void update(const ProgressSample& s);
  void finish();

 private:
  bool quiet_, terminal_;
  bool wrote_ = false;
};

std::string formatDuration(double seconds);

}  // namespace silt

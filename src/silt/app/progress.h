#pragma once
// Progress of a long run: a live line on a terminal, plain lines otherwise.
#include <cstdio>
#include <string>

namespace silt {

struct ProgressSample {
  double simTime, endTime;
  double startTime;  // simulated time at which this process began (0, or where a resumed run picked up)
  int frame, frameCount;
  unsigned long long steps;
  double dt;
  std::size_t particles;
  double particleStepsPerSecond;
  double wallSeconds;
};

// Wall seconds left, from the pace since this process began: simulated time
// done here, not since t = 0, so a resumed run does not promise too little.
// NaN while nothing is done yet.
double remainingSeconds(double simTime, double startTime, double endTime, double wallSeconds);

class ProgressReporter {
 public:
  explicit ProgressReporter(bool quiet);
  void update(const ProgressSample& s);
  void finish();

 private:
  bool quiet_, terminal_;
  bool wrote_ = false;
};

// Progress of a batch of items (frames rendered or meshed): "what k/N, ETA".
class TaskProgress {
 public:
  TaskProgress(std::string what, std::size_t total, bool quiet);
  void update(std::size_t done, double wallSeconds);
  void finish();

 private:
  std::string what_;
  std::size_t total_;
  bool quiet_, terminal_;
  bool wrote_ = false;
};

std::string formatDuration(double seconds);

}  // namespace silt

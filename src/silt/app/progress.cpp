#include "silt/app/progress.h"

#include <unistd.h>

#include <cmath>
#include <utility>

namespace silt {

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = long(seconds + 0.5);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

namespace {
// On a terminal the line replaces itself; otherwise each is a line of the log.
void printProgressLine(const char* line, bool terminal) {
  if (terminal) std::fprintf(stderr, "\r\033[K%s", line);
  else std::fprintf(stderr, "%s\n", line);
  std::fflush(stderr);
}
}  // namespace

ProgressReporter::ProgressReporter(bool quiet) : quiet_(quiet), terminal_(isatty(fileno(stderr)) != 0) {}

double remainingSeconds(double simTime, double startTime, double endTime, double wallSeconds) {
  const double done = simTime - startTime, left = endTime - simTime;
  if (left <= 0) return 0;
  return done > 0 ? wallSeconds * left / done : NAN;
}

void ProgressReporter::update(const ProgressSample& s) {
  if (quiet_) return;
  const double eta = remainingSeconds(s.simTime, s.startTime, s.endTime, s.wallSeconds);
  char line[256];
  std::snprintf(line, sizeof line,
                "t %.4f/%.4f s  frame %d/%d  steps %llu  dt %.2e s  particles %zu  %.2f M particle-steps/s  "
                "elapsed %s  ETA %s",
                s.simTime, s.endTime, s.frame, s.frameCount - 1, s.steps, s.dt, s.particles,
                s.particleStepsPerSecond * 1e-6, formatDuration(s.wallSeconds).c_str(), formatDuration(eta).c_str());
  printProgressLine(line, terminal_);
  wrote_ = true;
}

void ProgressReporter::finish() {
  if (terminal_ && wrote_ && !quiet_) std::fprintf(stderr, "\n");
}

TaskProgress::TaskProgress(std::string what, std::size_t total, bool quiet)
    : what_(std::move(what)), total_(total), quiet_(quiet), terminal_(isatty(fileno(stderr)) != 0) {}

void TaskProgress::update(std::size_t done, double wallSeconds) {
  if (quiet_) return;
  const double eta = done > 0 ? wallSeconds * double(total_ - done) / double(done) : NAN;
  char line[256];
  std::snprintf(line, sizeof line, "%s %zu/%zu  %.2f s each  elapsed %s  ETA %s", what_.c_str(), done, total_,
                done > 0 ? wallSeconds / double(done) : 0.0, formatDuration(wallSeconds).c_str(),
                formatDuration(eta).c_str());
  printProgressLine(line, terminal_);
  wrote_ = true;
}

void TaskProgress::finish() {
  if (terminal_ && wrote_ && !quiet_) std::fprintf(stderr, "\n");
}

}  // namespace silt

#include "silt/sim/run.h"

#include <cmath>

#include "silt/sim/step.h"

namespace silt {

int FrameSchedule::frameCount() const { return int(std::floor(endTime * fps + 1e-9)) + 1; }
double FrameSchedule::timeOf(int frame) const { return frame / fps; }

void runFrames(World& world, const FrameSchedule& schedule, const std::function<void(const World&, int)>& onFrame) {
  const int frames = schedule.frameCount();
  for (int k = 0; k < frames; ++k) {
    advanceTo(world, schedule.timeOf(k));
    onFrame(world, k);
  }
}

}  // namespace silt

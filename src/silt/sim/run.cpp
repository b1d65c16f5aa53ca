#include "silt/sim/run.h"

#include <cmath>

#include "silt/sim/step.h"

namespace silt {

int FrameSchedule::frameCount() const { return int(std::floor(endTime * fps + 1e-9)) + 1; }
double FrameSchedule::timeOf(int frame) const { return frame / fps; }

bool runFrames(World& world, const FrameSchedule& schedule, const std::function<void(const World&, int)>& onFrame,
               int firstFrame, const std::function<bool()>& stop) {
  const int frames = schedule.frameCount();
  for (int k = firstFrame; k < frames; ++k) {
    if (!advanceTo(world, schedule.timeOf(k), stop)) return false;
    onFrame(world, k);
  }
  return true;
}

}  // namespace silt

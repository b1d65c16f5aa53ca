#pragma once
// The frame loop shared by `silt run` and the validation tests: advance to
// each frame time, hand the frame to a sink.
#include <functional>

#include "silt/sim/world.h"

namespace silt {

struct FrameSchedule {
  double fps;
  double endTime;
  int frameCount() const;  // frames 0..N-1 at k / fps, the last at or before endTime
  double timeOf(int frame) const;
};

// Calls onFrame(world, k) at t = 0 and at every frame time up to endTime,
// starting at firstFrame (a resumed run starts after its checkpoint's frame).
// stop, if given, is asked between steps; when it says yes the loop returns
// false, leaving the world between two frames (a checkpoint resumes it).
bool runFrames(World& world, const FrameSchedule& schedule, const std::function<void(const World&, int)>& onFrame,
               int firstFrame = 0, const std::function<bool()>& stop = {});

}  // namespace silt

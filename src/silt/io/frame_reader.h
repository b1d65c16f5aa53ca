#pragma once
// Reads back the frames `silt run` wrote (particles_NNNNNN.ply) and the run's
// folder, for `silt surface` and `silt render`.
#include <stdexcept>
#include <string>
#include <vector>

#include "silt/io/frame.h"
#include "silt/scene/scene.h"

namespace silt {

class FrameReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The inverse of encodePly: float and int properties, vx vy vz as "velocity".
// Throws FrameReadError naming the file on anything else or on a short file.
Frame decodePly(const std::string& bytes, const std::string& path);
Frame readPlyFrame(const std::string& path);

// A float or int column of a frame as floats; empty if the frame has none.
std::vector<float> frameColumn(const Frame& frame, const std::string& name);

// The particles_NNNNNN.ply files of a run folder, sorted by frame number.
// Throws FrameReadError if there are none.
std::vector<std::pair<int, std::string>> listPlyFrames(const std::string& runDir);

}  // namespace silt

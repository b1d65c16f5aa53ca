#pragma once
// Checkpoints: the whole evolving state of a World (every particle column in
// storage order, time-step and frame counters, the mass ledger, the emitters'
// progress and random state), so that a resumed run continues bit for bit.
// What the scene determines (materials, boundaries, kernel) is rebuilt from
// the run's resolved scene instead.
//
// File: "SILTCKPT", format version, sizeof(Real), a JSON header, the raw
// columns, and an FNV-1a checksum of all of it. Written atomically.
#include <stdexcept>
#include <string>

#include "silt/sim/world.h"

namespace silt {

inline constexpr std::uint32_t kCheckpointFormat = 5;  // 2: the divergencePressure column; 3: densityPressure; 4: granularStress; 5: porePressure

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The bytes of a checkpoint of `world` after frame `frame` was written.
std::string encodeCheckpoint(const World& world, int frame);

// Writes encodeCheckpoint to path (temporary name, then rename).
void writeCheckpoint(const World& world, int frame, const std::string& path);

// Restores the evolving state from a checkpoint into a world freshly built
// from the same resolved scene; returns the frame it was taken at. Throws
// CheckpointError, naming the file and the reason, on a damaged file, one from
// another version of silt or precision, or one that does not fit the scene.
int readCheckpoint(const std::string& path, World& world);

}  // namespace silt

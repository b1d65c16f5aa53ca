#pragma once
// High-resolution sand grains for rendering (the paper's section 4: sand as
// many small grains). Each sand particle carries grainsPerParticle grains at
// pseudo-random offsets and sizes fixed by its id, so that a grain follows its
// particle from frame to frame and nothing flickers.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "silt/io/frame.h"

namespace silt {

struct Grains {
  std::vector<std::array<float, 3>> position;
  std::vector<float> radius;
  std::vector<float> saturation;
  std::vector<std::array<std::uint8_t, 3>> colour;
  std::size_t size() const { return radius.size(); }
};

// Dry light tan to wet dark brown, linear in saturation clamped to [0, 1].
std::array<float, 3> sandColour(float saturation);

// The offset (in units of the particle spacing) and the radius factor of
// grain k of the particle with this id; the same on every call.
void grainOffset(std::int64_t id, int k, float offset[3], float& radiusFactor);

// Grains of every sand particle of the frame (isSand[material]).
Grains makeGrains(const Frame& frame, const std::vector<bool>& isSand, double spacing, int grainsPerParticle);

// Binary PLY point cloud: x y z, radius (and pscale, Houdini's), saturation, red green blue.
std::string encodeGrainsPly(const Grains& grains);

}  // namespace silt

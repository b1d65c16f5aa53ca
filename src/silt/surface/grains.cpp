#include "silt/surface/grains.h"

#include "silt/core/ply.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "silt/io/frame_reader.h"

namespace silt {
namespace {

// SplitMix64 (Steele, Lea & Flood 2014): a well-mixed hash of (id, k).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

float unit(std::uint64_t& state) {  // uniform in [0, 1)
  state = mix(state);
  return float(state >> 40) * (1.0f / float(1 << 24));
}


}  // namespace

std::array<float, 3> sandColour(float saturation) {
  const float s = std::clamp(saturation, 0.0f, 1.0f);
  const std::array<float, 3> dry{0.86f, 0.74f, 0.53f}, wet{0.36f, 0.25f, 0.15f};
  return {dry[0] + s * (wet[0] - dry[0]), dry[1] + s * (wet[1] - dry[1]), dry[2] + s * (wet[2] - dry[2])};
}

void grainOffset(std::int64_t id, int k, float offset[3], float& radiusFactor) {
  std::uint64_t state = mix(std::uint64_t(id) * 64 + std::uint64_t(k));
  // Uniform in the ball of the particle's own volume (radius 0.62 dx), by rejection.
  for (;;) {
    for (int a = 0; a < 3; ++a) offset[a] = 2 * unit(state) - 1;
    if (offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2] <= 1) break;
  }
  for (int a = 0; a < 3; ++a) offset[a] *= 0.62f;
  radiusFactor = 0.8f + 0.4f * unit(state);
}

Grains makeGrains(const Frame& frame, const std::vector<bool>& isSand, double spacing, int grainsPerParticle) {
  const std::vector<float> material = frameColumn(frame, "material"), id = frameColumn(frame, "id");
  std::vector<float> saturation = frameColumn(frame, "saturation");
  if (saturation.empty()) saturation.assign(frame.count, 0.0f);
  // Grains fill about 60 % of a particle's volume dx^3, as a random packing does.
  const float grainRadius = float(spacing) * std::cbrt(0.6f / (grainsPerParticle * 4.18879f));
  Grains g;
  for (std::size_t i = 0; i < frame.count; ++i) {
    const std::size_t m = material.empty() ? 0 : std::size_t(material[i]);
    if (m >= isSand.size() || !isSand[m]) continue;
    const std::array<float, 3> c = sandColour(saturation[i]);
    const std::array<std::uint8_t, 3> rgb{std::uint8_t(255 * c[0] + 0.5f), std::uint8_t(255 * c[1] + 0.5f),
                                          std::uint8_t(255 * c[2] + 0.5f)};
    // Frame ids are stored as int32 and read back as float: exact up to 2^24 particles.
    const std::int64_t particleId = id.empty() ? std::int64_t(i) : std::int64_t(id[i]);
    for (int k = 0; k < grainsPerParticle; ++k) {
      float offset[3], factor;
      grainOffset(particleId, k, offset, factor);
      g.position.push_back({frame.position[3 * i] + float(spacing) * offset[0],
                            frame.position[3 * i + 1] + float(spacing) * offset[1],
                            frame.position[3 * i + 2] + float(spacing) * offset[2]});
      g.radius.push_back(grainRadius * factor);
      g.saturation.push_back(saturation[i]);
      g.colour.push_back(rgb);
    }
  }
  return g;
}

std::string encodeGrainsPly(const Grains& g) {
  const std::size_t n = g.size();
  static_assert(sizeof(g.position[0]) == 3 * sizeof(float) && sizeof(g.colour[0]) == 3);
  const float* xyz = reinterpret_cast<const float*>(g.position.data());
  const std::uint8_t* rgb = reinterpret_cast<const std::uint8_t*>(g.colour.data());
  const ply::ElementToWrite vertex{
      "vertex", n,
      {ply::column("x", ply::Type::Float32, xyz, 0, 3), ply::column("y", ply::Type::Float32, xyz, 1, 3),
       ply::column("z", ply::Type::Float32, xyz, 2, 3), ply::column("radius", ply::Type::Float32, g.radius.data()),
       // pscale: the radius again, under the name Houdini's instancing reads.
       ply::column("pscale", ply::Type::Float32, g.radius.data()),
       ply::column("saturation", ply::Type::Float32, g.saturation.data()),
       ply::column("red", ply::Type::UInt8, rgb, 0, 3), ply::column("green", ply::Type::UInt8, rgb, 1, 3),
       ply::column("blue", ply::Type::UInt8, rgb, 2, 3)},
      nullptr};
  return ply::encode({"silt sand grains"}, {vertex});
}

}  // namespace silt

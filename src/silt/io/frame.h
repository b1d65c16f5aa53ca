#pragma once
// A frame: the particle columns a writer puts in a file, in stable-id order
// so that frames compare bitwise across thread counts and reorderings.
#include <cstdint>
#include <string>
#include <vector>

#include "silt/sim/world.h"

namespace silt {

struct FrameAttribute {
  enum class Type { Float32, Int32 };
  std::string name;
  int components = 1;
  Type type = Type::Float32;
  std::vector<float> floats;          // components values per particle
  std::vector<std::int32_t> ints;
};

// The attributes whose components a PLY frame stores as named columns, which
// the frame reader gathers back into one attribute. Any other vector is
// written as name_0 name_1 ..., a scalar as its name.
struct GatheredColumns {
  const char* attribute;
  int components;
  const char* columns[6];
};
inline constexpr GatheredColumns kGatheredColumns[] = {
    {"velocity", 3, {"vx", "vy", "vz"}},
    {"granularStress", 6,
     {"granularStress_xx", "granularStress_yy", "granularStress_zz", "granularStress_xy", "granularStress_yz",
      "granularStress_zx"}},
};
// The (row, column) of the stress tensor that each granularStress column
// above holds, in the table's order: xx yy zz xy yz zx.
inline constexpr int kSymmetricTensorRow[6] = {0, 1, 2, 0, 1, 2};
inline constexpr int kSymmetricTensorColumn[6] = {0, 1, 2, 1, 2, 0};
// Those columns of one attribute; empty for an attribute not in the table.
std::vector<std::string> gatheredColumnNames(const std::string& attribute);

struct Frame {
  double time = 0;
  int index = 0;
  std::size_t count = 0;
  std::vector<float> position;  // x y z per particle
  std::vector<FrameAttribute> attributes;  // velocity, id, material, density, pressure, ...
};

// Gathers every written column from the world. New stages add their columns here.
// With druckerPrager sand the frame also carries granularStress: the stress
// the sand's stress solve carries (its deviator, Pa, tension positive; 0 for
// water), six components in the order xx yy zz xy yz zx, which ParaView reads
// as a symmetric tensor.
Frame collectFrame(const World& world, int index);

// Binary little-endian PLY point cloud: x y z vx vy vz id material density pressure ...
std::string encodePly(const Frame& frame);
// VTK XML UnstructuredGrid (.vtu), raw appended binary, one vertex cell per particle.
std::string encodeVtu(const Frame& frame);
// A ParaView collection (.pvd) listing the vtu frames with their times.
std::string encodePvd(const std::vector<std::pair<double, std::string>>& frames);

}  // namespace silt

#pragma once
// How much memory a scene will need, from its shapes and emitters alone,
// before anything is allocated, so that an oversized scene fails at once with
// a number instead of swapping or being killed hours in.
#include <cstdint>

#include "silt/scene/scene.h"

namespace silt {

struct MemoryEstimate {
  double particles = 0;         // box and sphere bodies plus what the emitters make by endTime
  double boundarySamples = 0;   // box and sphere walls; planes and meshes as the domain surface
  double bytes = 0;
};

// Bytes per particle: the store's columns (~125 B), neighbour lists and the
// per-pair porous fluxes (~40 neighbours x 8 B), grid copies and stage
// scratch (~200 B), rounded up; fig. 4 at 98k particles measured 1150 B per
// particle of resident memory, walls and program included.
inline constexpr double kBytesPerParticle = 1000;
inline constexpr double kBytesPerBoundarySample = 120;

MemoryEstimate estimateMemory(const Scene& scene);

// Physical memory of this machine in bytes (0 if unknown).
double physicalMemoryBytes();

}  // namespace silt

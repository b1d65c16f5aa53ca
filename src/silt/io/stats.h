#pragma once
#include <nlohmann/json.hpp>

#include "silt/sim/world.h"

namespace silt {

// One stats.jsonl line: time, frame, steps, dt, wall, particle count and
// mass per material, density error (mean and max of the compression
// max(0, rho/rho_0 - 1) over fluid particles), kinetic energy, emitted and
// removed particles and mass (cumulative).
nlohmann::ordered_json frameStats(const World& world, int frame, double wallSeconds);

}  // namespace silt

#pragma once
// A quiet start (simulation.settleTime, docs/model.md "A quiet start"). The
// bodies start on a cubic lattice, which is not at rest in SPH: under its own
// weight the lattice rearranges into a denser disordered packing (20 cm of
// water sinks by 0.34 % of its height), and the potential energy this frees
// comes out as particle-scale motion of centimetres per second that the
// water's viscosity takes seconds to damp. Settling lets that happen before
// t = 0, with the velocities damped, and starts the shot at rest.
#include <cstdint>

#include "silt/sim/world.h"

namespace silt {

// The damping time of the settling: each settling step scales the velocities
// by exp(-dt / tau). 20 ms is about the time sqrt(dx / g) of a particle's fall
// through its own size at dx = 4 mm, so the rearrangement is about critically
// damped at the usual spacings.
inline constexpr double kSettleDampingTime = 0.02;

// Steps the world for duration seconds with the settling stage list (no water
// flow, no emission, no removal; buildStages) and damped velocities, then sets
// it back to t = 0 at rest: velocities and accelerations zero, step counters,
// stage times and solver statistics cleared; positions and pressures (the
// solvers' warm starts) are kept. Returns the steps it took.
std::uint64_t settle(World& world, double duration);

}  // namespace silt

#pragma once
// One adaptive time step of the whole system, and the loop that lands on
// frame times.
#include <stdexcept>

#include "silt/sim/world.h"

namespace silt {

// The physics went wrong (non-finite state, time step under its floor). The
// command line exits with code 3 on it.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Delta t from every stage's limit under the scene's maximum (BT07 sec. 5):
// sound-speed CFL, force (0.25 sqrt(h/|a|)), viscosity (0.125 h^2/nu).
Real chooseTimeStep(const World& world);

// Neighbours, density, pressure, forces, integration, emission and domain
// removal; in that order (physics.md sec. 7.1 for the water part).
void step(World& world, Real dt);

// Steps until world.time == endTime exactly, shortening the last steps.
void advanceTo(World& world, double endTime);

}  // namespace silt

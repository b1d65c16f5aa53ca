#pragma once
// One adaptive time step of the whole system, and the loop that lands on
// frame times.
#include <functional>
#include <stdexcept>
#include <string>

#include "silt/sim/world.h"

namespace silt {

// The physics went wrong (non-finite state, time step under its floor). The
// command line exits with code 3 on it.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Delta t from every stage's limit under the scene's maximum (BT07 sec. 5):
// the pressure solver's (WCSPH: sound-speed CFL; DFSPH: velocity CFL), force
// (0.25 sqrt(h/|a|)), the viscosity solver's (explicit: 0.125 h^2/nu).
// The porous flow substeps inside its stage and binds no step.
TimeStepLimits timeStepLimits(const World& world);
Real chooseTimeStep(const World& world);

// Neighbours; porous flow, absorption and emission; density and pressure;
// forces; predicted velocity, then the sand stages on it; positions;
// emitters and domain removal (docs/model.md).
void step(World& world, Real dt);

// "neighbours 40%, porous 5%, ..." for the stages that took any time.
std::string describeStageSplit(const StageTimes& times);

// Steps until world.time == endTime exactly, shortening the last steps.
void advanceTo(World& world, double endTime);

// The same, asking stop (if given) before each step; false if it said yes.
bool advanceTo(World& world, double endTime, const std::function<bool()>& stop);

}  // namespace silt

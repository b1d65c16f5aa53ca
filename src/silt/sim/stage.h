#pragma once
// A stage of the time step: one physical process over the particle store,
// chosen and configured from the scene when the world is built (buildStages),
// then run in order by step() (docs/architecture.md, "The step"). A stage owns
// its scratch in World and reports its wall time into one StageTimes slot;
// the methods behind a stage (the pressure and viscosity solvers) own their
// parameters and their time-step limits. A process the scene does not need
// (porous flow without sand, XSPH at 0) has no stage, so the step holds no
// switch for it.
#include <memory>
#include <string>
#include <vector>

#include "silt/core/types.h"

namespace silt {

struct World;
struct StageTimes;

class Stage {
 public:
  virtual ~Stage() = default;
  // As docs/architecture.md and `silt bench` name it.
  virtual const char* name() const = 0;
  // The StageTimes member its wall time is added to.
  virtual double StageTimes::*timeSlot() const = 0;
  // Advances its process by dt (world.time is still the step's start).
  virtual void run(World& world, Real dt) = 0;
};

using StageList = std::vector<std::unique_ptr<Stage>>;

// The stages that world's scene needs, in the order of docs/model.md. Reads
// world.params, hasSand, hasStickyWalls and the solvers; keeps no reference
// to world, so the world can move. Settling (sim/settle.h) leaves out what
// adds, removes or moves water: the Darcy flow, absorption, the sand's and the
// emitters' emission, and the domain's removal.
StageList buildStages(const World& world, bool settling = false);

// "neighbours, material laws, density, ..." in order.
std::string describeStages(const StageList& stages);

}  // namespace silt

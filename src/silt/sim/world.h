#pragma once
// The simulated world: particles, boundaries, emitters and the constants the
// stages read. Built from a Scene by buildWorld; advanced by step().
#include <array>
#include <limits>
#include <cstdint>
#include <memory>
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/boundary/wall_friction.h"
#include "silt/boundary/wall_guard.h"
#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"
#include "silt/fluid/pressure_solver.h"
#include "silt/fluid/viscosity_solver.h"
#include "silt/granular/friction.h"
#include "silt/granular/plastic_stress.h"
#include "silt/granular/rigid_clusters.h"
#include "silt/porous/absorption.h"
#include "silt/porous/darcy.h"
#include "silt/porous/drag.h"
#include "silt/porous/emission.h"
#include "silt/porous/pore_pressure.h"
#include "silt/scene/emitters.h"
#include "silt/scene/scene.h"
#include "silt/sim/stage.h"

namespace silt {

struct SimulationParams {
  Real spacing;          // dx
  Real supportRadius;    // h_s = 2 dx
  Real smoothingLength;  // h = h_s / 2, used in time-step limits (BT07)
  Real speedOfSound;
  Vec3 gravity;
  Real cfl, maxTimeStep, minTimeStep, xsph, artificialViscosity;
  Real maxDensityError;  // rho / rho_0 - 1 above this stops the run
  int reorderEvery;
  Vec3 domainMin, domainMax;
  Real waterDensity, waterViscosity;  // the pore fluid: rho_w, mu_w (dynamic)
  int waterMaterial = -1;             // its material index, -1 if the scene has no fluid
  Real bulkVolume;                    // V = dx^3, a sand particle's bulk volume
  Real minFluidMass;                  // kg: lighter soaking water particles are absorbed whole
};

// What entered and left the world, per material, for the mass balance.
struct MassLedger {
  std::vector<std::uint64_t> emittedCount, removedCount;
  std::vector<std::uint64_t> blockedCount;  // emitter particles not made: their place was taken
  std::vector<double> emittedMass, removedMass, initialMass;
  double initialStoredWater = 0;
  std::uint64_t absorbedCount = 0;  // water particles absorbed whole by sand
  std::uint64_t sandEmittedCount = 0;  // water particles born from oversaturated sand
  std::uint64_t sandMergedCount = 0;   // light water particles topped up from it instead
  double sandEmittedMass = 0;          // kg of water the sand gave back
  double drainedWater = 0;             // kg of stored water that left through draining faces
};

// Wall-clock seconds per stage of the step, summed over steps.
struct StageTimes {
  double neighbours = 0;   // grid, neighbour lists, Morton reorder
  double porous = 0;       // Darcy flow, absorption, emission, saturation laws
  double density = 0;      // density (DFSPH: and the divergence-free solve)
  double forces = 0;       // viscosity, gravity, wall friction and repulsion
  double viscosity = 0;    // the implicit viscosity solve
  double pressure = 0;     // the pressure solver's force (WCSPH: Tait and the pair force; DFSPH: the density solve)
  double granular = 0;     // wall friction, stickiness, rigid test, friction stress, rigid clusters
  double integration = 0;  // velocity and position update, XSPH
  double emission = 0;     // emitters, added and removed particles
  double total() const { return neighbours + porous + density + forces + viscosity + pressure + granular + integration + emission; }
};

// The limits that chose one step (s), and which of them was the smallest.
// "frame": advanceTo shortened the step to land on a frame time.
enum class StepLimit : int { MaxTimeStep, Pressure, Acceleration, Viscosity, Frame, Count };
constexpr const char* kStepLimitNames[] = {"maxTimeStep", "pressure", "acceleration", "viscosity", "frame"};
struct TimeStepLimits {
  TimeStepLimits() { value.fill(std::numeric_limits<Real>::infinity()); }
  std::array<Real, std::size_t(StepLimit::Count)> value;  // infinity where a limit does not apply
  StepLimit binding = StepLimit::MaxTimeStep;
  Real chosen() const { return value[std::size_t(binding)]; }
};

struct World {
  Scene scene;  // resolved: speedOfSound filled in
  SimulationParams params;
  std::unique_ptr<PressureSolver> pressureSolver;  // simulation.pressureSolver
  PressureSolveReport pressureReport;              // the last step's iterations and errors
  std::unique_ptr<ViscositySolver> viscositySolver;  // simulation.viscositySolver
  ViscositySolveReport viscosityReport;              // the last step's
  StageList stages;  // what one step runs, in order (sim/stage.h); built from the scene
  CubicSplineKernel kernel{1};
  std::vector<MaterialParams> materials;
  ParticleStore particles;
  BoundaryParticles boundary;
  WallGuards wallGuards;  // a particle passing through a wall stops the run
  std::vector<EmitterState> emitters;
  bool hasSand = false;  // the granular stages run only then
  bool plasticSand = false;  // its model is "druckerPrager" (else "ld09")
  PlasticStressSettings plasticSettings;  // simulation.granularTolerance, granularIterations
  PlasticStressReport plasticReport;      // the last step's
  bool jointPlasticSolve = false;  // simulation.granularCoupling "joint" with a solver that corrects its density
  bool hasStickyWalls = false;  // a boundary with stickiness > 0
  InterphaseDragLaw interphaseDrag = InterphaseDragLaw::none;  // simulation.interphaseDrag
  bool effectiveStress = false;  // simulation.effectiveStress is "terzaghi"
  PorePressureSettings porePressureSettings;  // simulation.porePressureTolerance, porePressureIterations
  PorePressureReport porePressureReport;      // the last step's
  MassLedger ledger;

  double time = 0;
  std::uint64_t steps = 0;
  std::uint64_t particleSteps = 0;  // sum over steps of the particle count
  double lastTimeStep = 0;
  std::uint64_t densityIterations = 0, divergenceIterations = 0;  // pressure-solver iterations, summed over steps
  std::uint64_t viscosityIterations = 0;  // implicit viscosity iterations, summed over steps
  std::uint64_t granularIterations = 0;   // druckerPrager stress-solve iterations, summed over steps
  std::uint64_t porePressureIterations = 0;  // terzaghi pore-pressure iterations, summed over steps
  std::array<std::uint64_t, std::size_t(StepLimit::Count)> stepsBoundBy{};  // steps per binding limit, summed
  TimeStepLimits lastLimits;  // the last step's
  int lastPorousSubsteps = 0;   // the last step's Darcy substeps
  std::uint64_t settleSteps = 0;  // steps of the settling before t = 0 (sim/settle.h)
  StageTimes times;

  // Scratch shared by the stages of one step.
  UniformGrid grid;
  NeighbourLists fluidNeighbours, boundaryNeighbours, boundaryToFluid;
  std::vector<Vec3> velocityCorrection;
  std::vector<char> removeFlags;
  GranularScratch granular;
  PlasticStressScratch plastic;
  DragScratch drag;
  PorePressureScratch porePressure;
  ClusterScratch clusters;
  WallContacts wallContacts;  // rigid sand's wall friction, taken by its cluster
  WallFrictionSolveScratch wallFrictionSolve;  // the joint plastic solve's wall contacts
  PorousScratch porous;
  AbsorptionScratch absorption;
  EmissionScratch emission;  // its spawns are appended at the step's end
  std::vector<char> absorbedFlags;  // water particles absorbed whole this step, removed at its end
  int clusterCount = 0;
};

// Builds the initial state: lattice bodies, boundary samples, emitters, and
// settles the bodies for simulation.settleTime unless settle is false (a run
// resumed from its checkpoint). Throws SceneError or MeshError on bad input,
// before anything is written.
World buildWorld(const Scene& scene, bool settle = true);

}  // namespace silt

#include "silt/sim/stage.h"

#include <omp.h>

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "silt/boundary/stickiness.h"
#include "silt/boundary/wall_friction.h"
#include "silt/boundary/wall_guard.h"
#include "silt/boundary/wall_repulsion.h"
#include "silt/core/neighbour_grid.h"
#include "silt/fluid/non_pressure_forces.h"
#include "silt/fluid/xsph.h"
#include "silt/porous/pore_pressure.h"
#include "silt/sim/domain.h"
#include "silt/sim/step.h"
#include "silt/sim/world.h"

namespace silt {
namespace {

DarcyParams darcyParams(const SimulationParams& p) {
  return {p.waterDensity, p.waterViscosity, p.gravity, p.bulkVolume, p.smoothingLength};
}

// After the density stage: a particle compressed past simulation.maxDensityError
// means the pressure can no longer hold the flow (too small c, too large dt).
void checkDensity(const World& world) {
  const ParticleStore& ps = world.particles;
  const std::size_t n = ps.size();
  auto error = [&](std::size_t i) {
    const Real e = compression(ps.density[i], world.materials[ps.material[i]], ps.mass[i]);
    return std::isnan(e) ? std::numeric_limits<Real>::infinity() : e;  // NaN counts as the worst
  };
  Real worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, error(i));
  if (worst <= world.params.maxDensityError) return;
  std::size_t worstIndex = 0;  // the first particle at the worst, whatever the thread count
  while (error(worstIndex) < worst) ++worstIndex;
  std::ostringstream s;
  s << "the density stage at t = " << world.time << " s (step " << world.steps << "): particle id "
    << ps.id[worstIndex] << " (material " << world.scene.materials[ps.material[worstIndex]].name << ") at ("
    << ps.position[worstIndex].transpose() << ") is " << 100 * worst << " % over its rest density (density "
    << ps.density[worstIndex] << ", pressure " << ps.pressure[worstIndex] << ", velocity ("
    << ps.velocity[worstIndex].transpose() << ")), more than simulation.maxDensityError = "
    << world.params.maxDensityError << ". Try a larger simulation.speedOfSound or a smaller maxTimeStep or cfl.";
  throw SimulationError(s.str());
}

// After the positions move: a particle that passed through a wall means the
// walls no longer hold the flow (too large a step for the speed, or a wall
// thinner than the particles).
void checkWallEscape(const World& world, Real dt) {
  const std::optional<WallEscape> escape =
      findWallEscape(world.wallGuards, world.particles.position, world.particles.velocity, dt);
  if (!escape) return;
  const ParticleStore& ps = world.particles;
  const std::size_t i = escape->particle;
  static const char* faces[] = {"-x", "+x", "-y", "+y", "-z", "+z"};
  std::ostringstream s;
  s << "the integration stage at t = " << world.time + dt << " s (step " << world.steps << "): particle id " << ps.id[i]
    << " (material " << world.scene.materials[ps.material[i]].name << ") passed through boundaries["
    << escape->boundary << "] (" << world.wallGuards.wallNames[escape->boundary];
  if (escape->face >= 0) s << ", " << faces[escape->face] << " face";
  s << "): it moved from (" << escape->from.transpose() << ") to (" << escape->to.transpose()
    << ") with velocity (" << ps.velocity[i].transpose() << "), through the wall's far side at ("
    << escape->crossing.transpose() << "); density " << ps.density[i] << ", pressure " << ps.pressure[i]
    << ". Try a smaller simulation.maxTimeStep or cfl, a larger speedOfSound, or a wall thicker than the spacing.";
  throw SimulationError(s.str());
}


// Morton reorder every reorderEvery steps, the cell grid, the fluid and wall
// neighbour lists with their kernels, and their transpose (walls to fluid).
class NeighbourStage final : public Stage {
 public:
  const char* name() const override { return "neighbours"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::neighbours; }
  void run(World& world, Real) override {
    ParticleStore& ps = world.particles;
    const SimulationParams& p = world.params;
    if (world.steps % std::uint64_t(p.reorderEvery) == 0)
      ps.permute(mortonOrder(ps.position, p.domainMin, p.supportRadius));
    world.grid.build(ps.position, p.domainMin, p.domainMax - p.domainMin, p.supportRadius);
    // With the kernel's value and derivative per pair, which the step's pair loops read.
    findNeighbours(world.grid, ps.position, world.kernel, world.fluidNeighbours);
    findNeighbours(world.boundary.grid, ps.position, world.kernel, world.boundaryNeighbours);
    transposeNeighbours(world.boundaryNeighbours, world.boundary.size(), world.boundaryToFluid);
  }
};

// Darcy flow between sand particles (docs/model.md). The explicit exchange is
// stable only below its diffusion limit, so it substeps the step rather than
// bind it; each substep conserves water to rounding, as one step does, and is
// followed by the saturation -> material laws.
class DarcyFlowStage final : public Stage {
 public:
  const char* name() const override { return "darcy flow"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real dt) override {
    ParticleStore& ps = world.particles;
    const SimulationParams& p = world.params;
    startDarcyStep(ps.size(), world.porous);
    // Each substep's limit follows the wettest pore at its start: dry and
    // moist sand diffuse slower than full pores, over-full ones faster. The
    // material laws, which every substep ends with, give the next one's.
    Real wettest = updateMaterialLaws(ps, world.materials, p.waterDensity, p.bulkVolume);
    Real remaining = dt;
    int substeps = 0;
    while (remaining > 0) {
      const Real limit = porousTimeStepLimit(world.materials, darcyParams(p), wettest);
      const int left = porousSubsteps(remaining, limit);
      const Real substep = left == 1 ? remaining : remaining / Real(left);
      world.ledger.drainedWater +=
          diffuseStoredWater(ps, world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.kernel,
                             world.materials, darcyParams(p), substep, world.porous);
      wettest = updateMaterialLaws(ps, world.materials, p.waterDensity, p.bulkVolume);
      remaining = left == 1 ? Real(0) : remaining - substep;
      ++substeps;
    }
    world.lastPorousSubsteps = substeps;
  }
};

// Sand takes up the free water that touches it, then the material laws.
class AbsorptionStage final : public Stage {
 public:
  const char* name() const override { return "absorption"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real dt) override {
    ParticleStore& ps = world.particles;
    const SimulationParams& p = world.params;
    // With "terzaghi", saturated sand under free water stays full (absorption.h).
    const AbsorptionParams absorption{p.waterMaterial, p.waterDensity, p.bulkVolume, p.minFluidMass,
                                      world.effectiveStress};
    absorbWater(ps, world.fluidNeighbours, world.kernel, world.materials, absorption, dt, world.absorbedFlags,
                world.absorption);
    updateMaterialLaws(ps, world.materials, p.waterDensity, p.bulkVolume);
  }
};

// Oversaturated surface sand gives water back as free particles (appended at
// the step's end), booked in the ledger.
class SandEmissionStage final : public Stage {
 public:
  const char* name() const override { return "sand emission"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real) override {
    const SimulationParams& p = world.params;
    const EmissionResult e = emitWater(
        world.particles, world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.kernel,
        world.materials,
        {p.waterMaterial, p.waterDensity, p.bulkVolume, p.spacing, world.materials[p.waterMaterial].particleMass},
        world.absorbedFlags, world.emission);
    world.ledger.sandEmittedCount += e.spawned;
    world.ledger.sandMergedCount += e.merged;
    world.ledger.sandEmittedMass += e.mass;
  }
};

// Saturation -> cohesion, friction, viscosity, rest density per particle.
class MaterialLawsStage final : public Stage {
 public:
  const char* name() const override { return "material laws"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real) override {
    updateMaterialLaws(world.particles, world.materials, world.params.waterDensity, world.params.bulkVolume);
  }
};

FluidSystem fluidSystem(World& world) {
  return {world.particles,  world.fluidNeighbours, world.boundary,        world.boundaryNeighbours,
          world.boundaryToFluid, world.kernel,      world.materials,       world.params.gravity};
}

// The pressure solver's density (DFSPH: and its divergence-free solve), then
// the density guard.
class DensityStage final : public Stage {
 public:
  const char* name() const override { return "density"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::density; }
  void run(World& world, Real dt) override {
    FluidSystem fluid = fluidSystem(world);
    world.pressureReport = {};
    world.pressureSolver->computeDensity(fluid, dt, world.pressureReport);
    checkDensity(world);
  }
};

// Gravity, viscosity (when explicit), artificial viscosity, wall friction of
// the water, then the short-range wall repulsion.
class NonPressureForceStage final : public Stage {
 public:
  const char* name() const override { return "non-pressure forces"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::forces; }
  void run(World& world, Real dt) override {
    ParticleStore& ps = world.particles;
    const SimulationParams& p = world.params;
    const Real penaltySpeed = world.pressureSolver->penaltySpeed(dt, p.spacing);
    computeNonPressureAccelerations(
        ps, world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.materials,
        {p.gravity, p.smoothingLength, penaltySpeed, p.artificialViscosity, world.viscositySolver->explicitTerm()});
    applyWallRepulsion(ps, world.boundary, world.boundaryNeighbours, world.materials, p.spacing, penaltySpeed);
  }
};

// The implicit viscosity solve on the velocities after the other
// non-pressure forces (fluid/implicit_viscosity.h).
class ImplicitViscosityStage final : public Stage {
 public:
  const char* name() const override { return "implicit viscosity"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::viscosity; }
  void run(World& world, Real dt) override {
    world.viscositySolver->apply(world.particles, world.fluidNeighbours, world.kernel, world.materials,
                                 world.params.smoothingLength,
                                 dt, world.viscosityReport);
    world.viscosityIterations += std::uint64_t(world.viscosityReport.iterations);
  }
};

// The pressure solver's acceleration (WCSPH: Tait and the pair force; DFSPH:
// the constant-density solve).
class PressureStage final : public Stage {
 public:
  const char* name() const override { return "pressure"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::pressure; }
  void run(World& world, Real dt) override {
    FluidSystem fluid = fluidSystem(world);
    world.pressureSolver->addPressureAccelerations(fluid, dt, world.pressureReport);
    world.densityIterations += std::uint64_t(world.pressureReport.densityIterations);
    world.divergenceIterations += std::uint64_t(world.pressureReport.divergenceIterations);
  }
};

// The pore water's pressure in saturated sand (porous/pore_pressure.h), after
// the pressure solve whose free-water pressure it continues into the pores,
// before the sand's stages, which read p - p_w.
class PorePressureStage final : public Stage {
 public:
  const char* name() const override { return "pore pressure"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real) override {
    const SimulationParams& p = world.params;
    solvePorePressure(world.particles, world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.kernel,
                      world.materials, {p.waterDensity, p.gravity, p.bulkVolume, p.smoothingLength, p.spacing},
                      world.porePressureSettings, world.porePressure, world.porePressureReport);
    world.porePressureIterations += std::uint64_t(world.porePressureReport.iterations);
  }
};

// Symplectic Euler, first half: the predicted velocity v* = v + dt a, which
// the sand stages then correct.
class VelocityStage final : public Stage {
 public:
  const char* name() const override { return "velocity"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::integration; }
  void run(World& world, Real dt) override {
    ParticleStore& ps = world.particles;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) ps.velocity[i] += dt * ps.acceleration[i];
  }
};

// Drag between free water and sand on v* (porous/drag.h), before the sand
// stages, so that these see the momentum the water gave the skeleton.
class InterphaseDragStage final : public Stage {
 public:
  const char* name() const override { return "interphase drag"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real dt) override {
    applyInterphaseDrag(world.particles, world.fluidNeighbours, world.kernel, world.materials,
                        world.params.waterDensity, world.params.waterViscosity, dt, world.drag);
  }
};

// The skin friction of water flowing over sand on v* (porous/drag.h, "bedShear"),
// before the sand stages, which then see the traction the water gave the bed.
class BedShearStage final : public Stage {
 public:
  const char* name() const override { return "bed shear"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::porous; }
  void run(World& world, Real dt) override {
    applyBedShear(world.particles, world.fluidNeighbours, world.kernel, world.materials, world.params.waterDensity,
                  world.params.waterViscosity, world.params.gravity.norm(), dt, world.drag);
  }
};

// Sand on v* (docs/model.md): the rigid test and the frictional stress come
// first, so that the wall's braking of a block's bottom layer does not read as
// shear and break a sliding block apart.
class GranularStressStage final : public Stage {
 public:
  const char* name() const override { return "granular stress"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::granular; }
  void run(World& world, Real dt) override {
    GrainBuoyancy buoyancy;
    if (world.effectiveStress) buoyancy = {world.params.waterDensity, kSaturatedPores};  // where p_w is solved
    applyGranularFriction(world.particles, world.fluidNeighbours, world.materials,
                          world.params.spacing, world.params.gravity.norm(), dt, buoyancy, world.granular);
  }
};

// Sand as a Drucker-Prager rigid-plastic continuum (granular/plastic_stress.h):
// the stress solve on v*, in place of LD09's rigid test, friction and clusters.
class PlasticStressStage final : public Stage {
 public:
  const char* name() const override { return "plastic stress"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::granular; }
  void run(World& world, Real dt) override {
    solvePlasticStress(world.particles, world.fluidNeighbours, world.materials, world.plasticSettings,
                       dt, world.plastic, world.plasticReport);
    world.granularIterations += std::uint64_t(world.plasticReport.iterations);
  }
};

// The same solve iterated jointly with the pressure solver's density
// constraint and the walls' contact and friction (simulation.granularCoupling
// "joint", with DFSPH). Each iteration: the stress's velocities on top of the
// corrected v*; one iteration of the density pressure on them; one of the
// wall contact and Coulomb friction, with the pressure as it now is; then the
// stress, with its yield stress from that pressure. Solved one after the
// other, the pressure solve and the stress solve each undo the other's
// volumetric part, and static sand dilates at DFSPH's steps; with the wall
// friction applied before the stress solve, a floor that the stress's load
// reaches only within the solve holds a sliding block by a third of the
// Coulomb friction (docs/model.md, "Sand that fails by stress"). Stops when
// the stress and the density are both converged, or at the stress solve's cap.
class JointPlasticStressStage final : public Stage {
 public:
  const char* name() const override { return "plastic stress with pressure"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::granular; }
  void run(World& world, Real dt) override {
    ParticleStore& ps = world.particles;
    FluidSystem fluid = fluidSystem(world);
    PressureSolveReport correction;
    beginPlasticStress(ps, world.fluidNeighbours, world.materials, world.plasticSettings, dt,
                       world.plastic, world.plasticReport);
    beginWallFrictionSolve(ps, world.boundary, world.boundaryNeighbours, world.kernel, world.materials,
                           world.params.spacing, world.wallFrictionSolve);
    // Block Gauss-Seidel: each constraint sees the others' latest velocity
    // changes (evaluated at the same velocities, the stress and the pressure
    // updates together diverged in the tenth step of a standing column).
    for (int iteration = 0; iteration < world.plasticSettings.maxIterations; ++iteration) {
      plasticStressVelocities(ps, world.materials, dt, world.plastic);
      const bool densityDone =
          world.pressureSolver->densityCorrectionIteration(fluid, dt, world.plastic.velocity, ps.velocity, correction);
      wallFrictionIteration(ps, world.boundary, world.boundaryNeighbours, world.kernel, world.materials, dt,
                            world.plastic.velocity, ps.velocity, world.wallFrictionSolve);
      const bool stressDone =
          plasticStressUpdate(ps, world.materials, world.plasticSettings, true, world.plastic, world.plasticReport);
      if (stressDone && densityDone) break;
    }
    finishPlasticStress(ps, world.materials, dt, world.plastic, world.plasticReport);
    world.pressureSolver->finishDensityCorrection(fluid);
    world.granularIterations += std::uint64_t(world.plasticReport.iterations);
    world.densityIterations += std::uint64_t(correction.densityIterations);
    world.pressureReport.densityIterations += correction.densityIterations;
    if (correction.densityIterations > 0) world.pressureReport.densityError = correction.densityError;
  }
};

// Coulomb friction of sand on the walls (with LD09's clusters, its rigid
// particles' share is kept for their cluster).
class WallFrictionStage final : public Stage {
 public:
  explicit WallFrictionStage(bool deferRigid) : deferRigid_(deferRigid) {}
  const char* name() const override { return "wall friction"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::granular; }
  void run(World& world, Real dt) override {
    applyWallFriction(world.particles, world.boundary, world.boundaryNeighbours, world.kernel, world.materials,
                      world.params.spacing, dt, deferRigid_, world.wallContacts);
  }

 private:
  bool deferRigid_;
};

// Wet sand held by sticky walls (boundaries with stickiness > 0).
class StickinessStage final : public Stage {
 public:
  const char* name() const override { return "stickiness"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::granular; }
  void run(World& world, Real dt) override {
    applyStickiness(world.particles, world.boundary, world.boundaryNeighbours, world.kernel, world.materials,
                    world.params.supportRadius, dt);
  }
};

// Connected rigid sand moves as rigid bodies, with the summed wall forces.
class RigidClusterStage final : public Stage {
 public:
  const char* name() const override { return "rigid clusters"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::granular; }
  void run(World& world, Real) override {
    world.clusterCount = findRigidClusters(world.particles, world.fluidNeighbours, world.materials, world.clusters);
    projectRigidClusters(world.particles, world.clusterCount, Real(0.5) * world.params.spacing,
                         world.wallContacts.normal, world.wallContacts.capacity);
  }
};

// XSPH velocity smoothing (simulation.xsph > 0).
class XsphStage final : public Stage {
 public:
  const char* name() const override { return "xsph"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::integration; }
  void run(World& world, Real) override {
    applyXsph(world.particles, world.fluidNeighbours, world.kernel, world.params.xsph, world.velocityCorrection);
  }
};

// Symplectic Euler, second half: x += dt v, then the wall guard.
class PositionStage final : public Stage {
 public:
  const char* name() const override { return "positions"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::integration; }
  void run(World& world, Real dt) override {
    ParticleStore& ps = world.particles;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) ps.position[i] += dt * ps.velocity[i];
    checkWallEscape(world, dt);
  }
};

// Emitters add particles, absorbed and escaped ones leave (booked): the only
// place where the particle count changes.
class EmitRemoveStage final : public Stage {
 public:
  const char* name() const override { return "emit and remove"; }
  double StageTimes::*timeSlot() const override { return &StageTimes::emission; }
  void run(World& world, Real dt) override { emitAndRemove(world, world.time, world.time + dt); }
};

}  // namespace

StageList buildStages(const World& world, bool settling) {
  StageList stages;
  auto add = [&stages](auto stage) { stages.push_back(std::make_unique<decltype(stage)>(stage)); };
  const bool hasWater = world.params.waterMaterial >= 0;
  add(NeighbourStage{});
  if (world.hasSand && !settling) {
    add(DarcyFlowStage{});
    if (hasWater) {
      add(AbsorptionStage{});
      add(SandEmissionStage{});
    }
  }
  add(MaterialLawsStage{});
  add(DensityStage{});
  add(NonPressureForceStage{});
  if (!world.viscositySolver->explicitTerm()) add(ImplicitViscosityStage{});
  add(PressureStage{});
  if (world.hasSand && world.effectiveStress) add(PorePressureStage{});
  add(VelocityStage{});
  if (world.hasSand && hasWater && world.interphaseDrag == InterphaseDragLaw::darcyForchheimer)
    add(InterphaseDragStage{});
  if (world.hasSand && hasWater && world.interphaseDrag == InterphaseDragLaw::bedShear) add(BedShearStage{});
  if (world.hasSand && world.plasticSand) {
    if (world.jointPlasticSolve) {
      // The walls' contact and friction are iterated within the joint solve.
      if (world.hasStickyWalls) add(StickinessStage{});
      add(JointPlasticStressStage{});
    } else {
      // The walls' friction first: the stress solve then spreads its impulse
      // over the sand that the stress holds together.
      add(WallFrictionStage{false});
      if (world.hasStickyWalls) add(StickinessStage{});
      add(PlasticStressStage{});
    }
  } else if (world.hasSand) {
    add(GranularStressStage{});
    add(WallFrictionStage{true});
    if (world.hasStickyWalls) add(StickinessStage{});
    add(RigidClusterStage{});
  }
  if (world.params.xsph > 0) add(XsphStage{});
  add(PositionStage{});
  if (!settling) add(EmitRemoveStage{});
  return stages;
}

std::string describeStages(const StageList& stages) {
  std::string out;
  for (const auto& stage : stages) {
    if (!out.empty()) out += ", ";
    out += stage->name();
  }
  return out;
}

}  // namespace silt

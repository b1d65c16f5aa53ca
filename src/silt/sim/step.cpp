#include "silt/sim/step.h"

#include <omp.h>

#include <cmath>
#include <limits>
#include <optional>
#include <cstdio>
#include <sstream>

#include "silt/boundary/stickiness.h"
#include "silt/boundary/wall_friction.h"
#include "silt/boundary/wall_guard.h"
#include "silt/boundary/wall_repulsion.h"
#include "silt/fluid/non_pressure_forces.h"
#include "silt/fluid/xsph.h"
#include "silt/sim/domain.h"

namespace silt {
namespace {

DarcyParams darcyParams(const SimulationParams& p) {
  return {p.waterDensity, p.waterViscosity, p.gravity, p.bulkVolume, p.smoothingLength};
}

struct Extremes {
  Real maxSpeed2 = 0, maxAcceleration2 = 0;
  bool finite = true;
};

Extremes measureExtremes(const ParticleStore& particles) {
  Real speed2 = 0, accel2 = 0;
  int finite = 1;
  const std::size_t n = particles.size();
#pragma omp parallel for schedule(static) reduction(max : speed2, accel2) reduction(min : finite)
  for (std::size_t i = 0; i < n; ++i) {
    const Real s = particles.velocity[i].squaredNorm(), a = particles.acceleration[i].squaredNorm();
    if (!std::isfinite(s) || !std::isfinite(a) || !particles.position[i].allFinite()) finite = 0;
    speed2 = std::max(speed2, s);
    accel2 = std::max(accel2, a);
  }
  return {speed2, accel2, finite != 0};
}

[[noreturn]] void reportNonFinite(const World& world) {
  const ParticleStore& ps = world.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.position[i].allFinite() && ps.velocity[i].allFinite() && ps.acceleration[i].allFinite() &&
        std::isfinite(ps.density[i]))
      continue;
    std::ostringstream s;
    s << "the simulation blew up at t = " << world.time << " s (step " << world.steps << "): particle id "
      << ps.id[i] << " has position (" << ps.position[i].transpose() << "), velocity (" << ps.velocity[i].transpose()
      << "), density " << ps.density[i] << ", pressure " << ps.pressure[i]
      << ". Try a smaller simulation.maxTimeStep or cfl, or a larger speedOfSound.";
    throw SimulationError(s.str());
  }
  throw SimulationError("the simulation blew up: non-finite values");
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

// Sand on the predicted velocities v* (docs/model.md): the
// rigid test and frictional stress, then wall friction and stickiness, then
// rigid clusters (which thus move with the summed wall forces). The rigid test
// comes first so that the wall's braking of a block's bottom layer does not
// read as shear and break a sliding block apart.
void granularStages(World& world, Real dt) {
  ParticleStore& ps = world.particles;
  applyGranularFriction(ps, world.fluidNeighbours, world.kernel, world.materials, world.params.spacing,
                        world.params.gravity.norm(), dt, world.granular);
  applyWallFriction(ps, world.boundary, world.boundaryNeighbours, world.kernel, world.materials,
                    world.params.spacing, dt, world.wallContacts);
  if (world.hasStickyWalls)
    applyStickiness(ps, world.boundary, world.boundaryNeighbours, world.kernel, world.materials,
                    world.params.supportRadius, dt);
  world.clusterCount = findRigidClusters(ps, world.fluidNeighbours, world.materials, world.clusters);
  projectRigidClusters(ps, world.clusterCount, Real(0.5) * world.params.spacing, world.wallContacts.normal,
                       world.wallContacts.capacity);
}

// Water in sand (docs/model.md): Darcy flow between sand
// particles, absorption of touching water, emission from oversaturated
// surface sand; each followed by the saturation -> material laws.
void porousStages(World& world, Real dt) {
  ParticleStore& ps = world.particles;
  const SimulationParams& p = world.params;
  // The explicit Darcy exchange is stable only below its diffusion limit, so
  // it substeps the step rather than bind it (each substep conserves water to
  // rounding, as one step does).
  const int substeps = porousSubsteps(dt, porousTimeStepLimit(world.materials, darcyParams(p)));
  startDarcyStep(ps.size(), world.porous);
  for (int k = 0; k < substeps; ++k) {
    diffuseStoredWater(ps, world.fluidNeighbours, world.kernel, world.materials, darcyParams(p), dt / Real(substeps),
                       world.porous);
    updateMaterialLaws(ps, world.materials, p.waterDensity, p.bulkVolume);
  }
  world.lastPorousSubsteps = substeps;
  if (p.waterMaterial < 0) return;
  absorbWater(ps, world.fluidNeighbours, world.kernel, world.materials,
              {p.waterMaterial, p.waterDensity, p.bulkVolume, p.minFluidMass}, dt, world.absorbedFlags,
              world.absorption);
  updateMaterialLaws(ps, world.materials, p.waterDensity, p.bulkVolume);
  const EmissionResult e = emitWater(
      ps, world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.kernel, world.materials,
      {p.waterMaterial, p.waterDensity, p.bulkVolume, p.spacing, world.materials[p.waterMaterial].particleMass},
      world.absorbedFlags, world.emission);
  world.ledger.sandEmittedCount += e.spawned;
  world.ledger.sandMergedCount += e.merged;
  world.ledger.sandEmittedMass += e.mass;
}

}  // namespace

TimeStepLimits timeStepLimits(const World& world) {
  const SimulationParams& p = world.params;
  const Extremes e = measureExtremes(world.particles);
  if (!e.finite) reportNonFinite(world);
  const Real h = p.smoothingLength;
  TimeStepLimits limits;
  auto set = [&limits](StepLimit which, Real value) { limits.value[std::size_t(which)] = value; };
  set(StepLimit::MaxTimeStep, p.maxTimeStep);
  set(StepLimit::Pressure, world.pressureSolver->timeStepLimit(h, p.cfl, std::sqrt(e.maxSpeed2)));
  if (e.maxAcceleration2 > 0) set(StepLimit::Acceleration, Real(0.25) * std::sqrt(h / std::sqrt(e.maxAcceleration2)));
  Real maxViscosity = 0;
  for (const auto& m : world.materials) maxViscosity = std::max(maxViscosity, m.kinematicViscosity);
  if (world.hasSand)  // mud viscosity is per particle (docs/model.md)
    for (const auto& m : world.materials)
      if (m.isSand) maxViscosity = std::max(maxViscosity, m.kinematicViscosity + m.law.mudViscosity / m.restDensity);
  set(StepLimit::Viscosity, world.viscositySolver->timeStepLimit(h, maxViscosity));
  // The first smallest, so that ties always name the same limit.
  for (int k = 0; k < int(StepLimit::Frame); ++k)
    if (limits.value[std::size_t(k)] < limits.chosen()) limits.binding = StepLimit(k);
  return limits;
}

Real chooseTimeStep(const World& world) { return timeStepLimits(world).chosen(); }

// One time step, the stages in the order of docs/model.md
void step(World& world, Real dt) {
  ParticleStore& ps = world.particles;
  const SimulationParams& p = world.params;
  StageTimes& times = world.times;
  double clock = omp_get_wtime();
  auto lap = [&clock](double& stage) {
    const double now = omp_get_wtime();
    stage += now - clock;
    clock = now;
  };

  if (world.steps % std::uint64_t(p.reorderEvery) == 0)
    ps.permute(mortonOrder(ps.position, p.domainMin, p.supportRadius));
  world.grid.build(ps.position, p.domainMin, p.domainMax - p.domainMin, p.supportRadius);
  findNeighbours(world.grid, ps.position, p.supportRadius, world.fluidNeighbours);
  findNeighbours(world.boundary.grid, ps.position, p.supportRadius, world.boundaryNeighbours);
  transposeNeighbours(world.boundaryNeighbours, world.boundary.size(), world.boundaryToFluid);
  lap(times.neighbours);

  if (world.hasSand) porousStages(world, dt);
  updateMaterialLaws(ps, world.materials, p.waterDensity, p.bulkVolume);
  lap(times.porous);

  FluidSystem fluid{ps,           world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.boundaryToFluid,
                    world.kernel, world.materials,        p.gravity};
  world.pressureReport = {};
  world.pressureSolver->computeDensity(fluid, dt, world.pressureReport);
  checkDensity(world);
  lap(times.density);

  computeNonPressureAccelerations(ps, world.fluidNeighbours, world.boundary, world.boundaryNeighbours, world.kernel,
                                  world.materials,
                                  {p.gravity, p.smoothingLength, world.pressureSolver->penaltySpeed(dt, p.spacing),
                                   p.artificialViscosity, world.viscositySolver->explicitTerm()});
  applyWallRepulsion(ps, world.boundary, world.boundaryNeighbours, world.materials, p.spacing,
                     world.pressureSolver->penaltySpeed(dt, p.spacing));
  lap(times.forces);
  world.viscositySolver->apply(ps, world.fluidNeighbours, world.kernel, p.smoothingLength, dt, world.viscosityReport);
  world.viscosityIterations += std::uint64_t(world.viscosityReport.iterations);
  lap(times.viscosity);
  world.pressureSolver->addPressureAccelerations(fluid, dt, world.pressureReport);
  world.densityIterations += std::uint64_t(world.pressureReport.densityIterations);
  world.divergenceIterations += std::uint64_t(world.pressureReport.divergenceIterations);
  lap(times.pressure);

  // Symplectic Euler: the predicted velocity v*, the sand stages on it, then positions.
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) ps.velocity[i] += dt * ps.acceleration[i];
  lap(times.integration);
  if (world.hasSand) granularStages(world, dt);
  lap(times.granular);
  if (p.xsph > 0) applyXsph(ps, world.fluidNeighbours, world.kernel, p.xsph, world.velocityCorrection);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) ps.position[i] += dt * ps.velocity[i];
  checkWallEscape(world, dt);
  lap(times.integration);

  world.particleSteps += n;
  const double tNew = world.time + dt;
  emitAndRemove(world, world.time, tNew);
  world.time = tNew;
  ++world.steps;
  world.lastTimeStep = dt;
  lap(times.emission);
}

std::string describeStageSplit(const StageTimes& t) {
  const double total = t.total() > 0 ? t.total() : 1;
  const std::pair<const char*, double> stages[] = {
      {"neighbours", t.neighbours}, {"porous", t.porous},           {"density", t.density},
      {"forces", t.forces},         {"viscosity", t.viscosity},   {"pressure", t.pressure},     {"granular", t.granular},       {"integration", t.integration},
      {"emit/remove", t.emission}};
  std::string out;
  char buffer[64];
  for (const auto& [name, seconds] : stages) {
    if (seconds <= 0) continue;
    std::snprintf(buffer, sizeof buffer, "%s%s %.0f%%", out.empty() ? "" : ", ", name, 100 * seconds / total);
    out += buffer;
  }
  return out;
}

void advanceTo(World& world, double endTime) { advanceTo(world, endTime, {}); }

bool advanceTo(World& world, double endTime, const std::function<bool()>& stop) {
  while (world.time < endTime) {
    if (stop && stop()) return false;
    TimeStepLimits limits = timeStepLimits(world);
    Real dt = limits.chosen();
    if (dt < world.params.minTimeStep) {
      std::ostringstream s;
      s << "the time step fell to " << dt << " s at t = " << world.time << " s (its " << kStepLimitNames[int(limits.binding)]
        << " limit), below simulation.minTimeStep = " << world.params.minTimeStep
        << " s: the accelerations are out of bounds (the simulation is unstable)";
      throw SimulationError(s.str());
    }
    // Land exactly on the frame time without a sliver of a step.
    const double remaining = endTime - world.time;
    const bool last = remaining <= double(dt);
    if (last) dt = Real(remaining);
    else if (remaining < 1.5 * double(dt)) dt = Real(0.5 * remaining);
    if (dt < limits.chosen()) {
      limits.value[std::size_t(StepLimit::Frame)] = dt;
      limits.binding = StepLimit::Frame;
    }
    step(world, dt);
    world.lastLimits = limits;
    ++world.stepsBoundBy[std::size_t(limits.binding)];
    if (last) world.time = endTime;
  }
  return true;
}

}  // namespace silt

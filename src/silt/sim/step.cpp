#include "silt/sim/step.h"

#include <omp.h>

#include <cmath>
#include <limits>
#include <cstdio>
#include <sstream>


namespace silt {
namespace {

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

// One time step: the world's stages in order (sim/stage.h), each timed into
// its StageTimes slot.
void step(World& world, Real dt) {
  const std::size_t n = world.particles.size();  // the count changes only in the last stage
  double clock = omp_get_wtime();
  for (const auto& stage : world.stages) {
    stage->run(world, dt);
    const double now = omp_get_wtime();
    world.times.*(stage->timeSlot()) += now - clock;
    clock = now;
  }
  world.particleSteps += n;
  world.time += dt;
  ++world.steps;
  world.lastTimeStep = dt;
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
    // A target within rounding of now (a frame time and a caller's sum of
    // chunks that differ in the last bits) is reached without a step: a step of
    // 1e-17 s asks DFSPH for the pressure that removes the density error in
    // that time, ~1/dt^2, and the sand stages then read it.
    if (remaining < 1e-6 * double(dt)) {
      world.time = endTime;
      break;
    }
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

#include "silt/sim/settle.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "silt/sim/step.h"

namespace silt {

std::uint64_t settle(World& world, double duration) {
  if (duration <= 0) return 0;
  StageList settling = buildStages(world, true);
  std::swap(world.stages, settling);
  std::uint64_t steps = 0;
  while (world.time < duration) {
    const Real dt = Real(std::min(double(chooseTimeStep(world)), duration - world.time));
    step(world, dt);
    const Real keep = Real(std::exp(-double(dt) / kSettleDampingTime));
    ParticleStore& ps = world.particles;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) ps.velocity[i] *= keep;
    ++steps;
  }
  std::swap(world.stages, settling);

  ParticleStore& ps = world.particles;
  std::fill(ps.velocity.begin(), ps.velocity.end(), Vec3::Zero());
  std::fill(ps.acceleration.begin(), ps.acceleration.end(), Vec3::Zero());
  world.time = 0;
  world.steps = 0;
  world.particleSteps = 0;
  world.lastTimeStep = 0;
  world.densityIterations = world.divergenceIterations = world.viscosityIterations = world.granularIterations = world.porePressureIterations = 0;
  world.stepsBoundBy = {};
  world.lastLimits = TimeStepLimits{};
  world.lastPorousSubsteps = 0;
  world.pressureReport = {};
  world.viscosityReport = {};
  world.times = StageTimes{};
  world.settleSteps = steps;
  return steps;
}

}  // namespace silt

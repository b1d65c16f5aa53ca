#include "silt/sim/domain.h"

namespace silt {

namespace {
// No emitter particle closer than this (in dx) to another: a jet's layers
// leave one dx apart, so its own stream never blocks it.
constexpr double kEmitterClearance = 0.75;
}  // namespace

void emitAndRemove(World& world, double t0, double t1) {
  ParticleStore& ps = world.particles;
  // The grid holds the particles of this step's start (same indices, moved by
  // at most a fraction of dx since); those added after it are checked one by one.
  const std::size_t inGrid = ps.size();
  const double clearance = kEmitterClearance * world.params.spacing, clearance2 = clearance * clearance;
  auto isClear = [&](const Vec3d& place) {
    bool clear = true;
    const std::uint32_t* sortedIndex = world.grid.sortedIndex();
    world.grid.forEachCandidateRun(place.cast<Real>(), [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t k = begin; k < end && clear; ++k)
        if ((ps.position[sortedIndex[k]].cast<double>() - place).squaredNorm() < clearance2) clear = false;
    });
    for (std::size_t j = inGrid; j < ps.size() && clear; ++j)
      if ((ps.position[j].cast<double>() - place).squaredNorm() < clearance2) clear = false;
    return clear;
  };
  for (auto& emitter : world.emitters) {
    const MaterialIndex m = emitter.spec.material;
    const Emission e = emit(emitter, t0, t1, world.params.spacing, world.materials[m].particleMass, ps, isClear);
    world.ledger.emittedCount[m] += e.count;
    world.ledger.emittedMass[m] += e.mass;
    world.ledger.blockedCount[m] += e.blocked;
  }
  // Water that oversaturated sand gave back this step (porous/emission).
  for (const Spawn& s : world.emission.spawns) ps.add(s.position, s.velocity, s.mass, MaterialIndex(world.params.waterMaterial));
  world.emission.spawns.clear();
  const std::size_t n = ps.size();
  world.removeFlags.assign(n, 0);
  bool any = false;
  // Water absorbed whole by sand this step: its mass is in the sand already.
  for (std::size_t i = 0; i < world.absorbedFlags.size() && i < n; ++i)
    if (world.absorbedFlags[i]) {
      world.removeFlags[i] = 1;
      ++world.ledger.absorbedCount;
      any = true;
    }
  world.absorbedFlags.clear();
  const Vec3 lo = world.params.domainMin, hi = world.params.domainMax;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = ps.position[i];
    if (!world.removeFlags[i] && ((x.array() < lo.array()).any() || (x.array() > hi.array()).any())) {
      world.removeFlags[i] = 1;
      ++world.ledger.removedCount[ps.material[i]];
      world.ledger.removedMass[ps.material[i]] += ps.mass[i];
      any = true;
    }
  }
  if (any) ps.removeFlagged(world.removeFlags);
}

}  // namespace silt

#include "silt/boundary/wall_friction.h"

#include <cmath>
#include <limits>

namespace silt {
namespace {

// What a sand particle's wall samples give its contact: the normal
// n = -sum_b V_b grad W_ib / |.|, the kernel-weighted mean of the samples'
// mu_b, and the nearest sample's squared distance. valid is false where the
// sums vanish.
struct WallNeighbourhood {
  Vec3 normal = Vec3::Zero();
  Real friction = 0;
  Real nearest2 = std::numeric_limits<Real>::max();
  bool valid = false;
};

WallNeighbourhood wallNeighbourhood(const ParticleStore& particles, const BoundaryParticles& boundary,
                                    const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                                    std::size_t i) {
  WallNeighbourhood out;
  Vec3 away = Vec3::Zero();
  Real frictionSum = 0, weightSum = 0;
  for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
    const std::uint32_t b = boundaryNeighbours.index[k];
    const Vec3 xib = particles.position[i] - boundary.position[b];
    const Real r2 = xib.squaredNorm(), r = std::sqrt(r2);
    out.nearest2 = std::min(out.nearest2, r2);
    away -= boundary.volume[b] * kernel.gradient(xib, r);
    const Real w = kernel.value(r);
    frictionSum += w * boundary.sandFriction[b];
    weightSum += w;
  }
  const Real awayNorm = away.norm();
  if (awayNorm <= 0 || weightSum <= 0) return out;
  out.normal = away / awayNorm;
  out.friction = frictionSum / weightSum;
  out.valid = true;
  return out;
}

// The normal part of the wall's pressure acceleration on sand particle i, at
// least 0. The skeleton presses on the wall with the effective pressures
// p - p_w (Terzaghi; p_w = 0 unless "terzaghi"): the pore water's share pushes
// the wall without friction.
Real wallNormalAcceleration(const ParticleStore& particles, const BoundaryParticles& boundary,
                            const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                            const MaterialParams& mi, std::size_t i, const Vec3& normal) {
  const Vec3 xi = particles.position[i];
  const Real rho = particles.density[i], rho0 = particleRestDensity(mi, particles.mass[i]);
  const Real porePressure = particles.porePressure[i];
  const Real effectivePressure = particles.pressure[i] - porePressure;
  Vec3 wallAcceleration = Vec3::Zero();
  for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
    const std::uint32_t b = boundaryNeighbours.index[k];
    const Vec3 xib = xi - boundary.position[b];
    const Vec3 gradW = kernel.gradient(xib, xib.norm());
    wallAcceleration -= rho0 * boundary.volume[b] *
                        (effectivePressure / (rho * rho) + (boundary.pressure[b] - porePressure) / (rho0 * rho0)) *
                        gradW;
  }
  return std::max(Real(0), wallAcceleration.dot(normal));
}

}  // namespace

void applyWallFriction(ParticleStore& particles, const BoundaryParticles& boundary,
                       const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                       const std::vector<MaterialParams>& materials, Real contactDistance, Real dt,
                       bool deferRigid, WallContacts& deferred) {
  const Real contact2 = contactDistance * contactDistance;
  const std::size_t n = particles.size();
  deferred.normal.resize(n);
  deferred.capacity.assign(n, Real(0));
  // Dynamic: only sand (or the interface) works here, and the Morton order groups it,
  // so equal index ranges would be unequal work. Each iteration writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialParams& mi = materials[particles.material[i]];
    if (!mi.isSand || boundaryNeighbours.begin(i) == boundaryNeighbours.end(i)) continue;
    const WallNeighbourhood wall = wallNeighbourhood(particles, boundary, boundaryNeighbours, kernel, i);
    if (!wall.valid) continue;
    const Vec3& normal = wall.normal;
    const Real normalAcceleration =
        wallNormalAcceleration(particles, boundary, boundaryNeighbours, kernel, mi, i, normal);
    Vec3& v = particles.velocity[i];
    const Real normalSpeed = v.dot(normal);
    const Real stopped = (normalSpeed < 0 && wall.nearest2 < contact2) ? -normalSpeed : Real(0);  // inelastic contact
    const Vec3 tangential = v - normalSpeed * normal;
    v = tangential + (normalSpeed + stopped) * normal;
    const Real capacity = wall.friction * (dt * normalAcceleration + stopped);
    if (deferRigid && particles.rigid[i]) {  // its cluster takes the friction as one body
      deferred.normal[i] = normal;
      deferred.capacity[i] = capacity;
      continue;
    }
    const Real speed = tangential.norm();
    if (speed <= 0) continue;
    v -= (std::min(speed, capacity) / speed) * tangential;
  }
}

void beginWallFrictionSolve(const ParticleStore& particles, const BoundaryParticles& boundary,
                            const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                            const std::vector<MaterialParams>& materials, Real contactDistance,
                            WallFrictionSolveScratch& scratch) {
  const Real contact2 = contactDistance * contactDistance;
  const std::size_t n = particles.size();
  scratch.normal.assign(n, Vec3::Zero());
  scratch.friction.assign(n, Real(0));
  scratch.touching.assign(n, 0);
  scratch.normalChange.assign(n, Real(0));
  scratch.tangentialChange.assign(n, Vec3::Zero());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!materials[particles.material[i]].isSand || boundaryNeighbours.begin(i) == boundaryNeighbours.end(i))
      continue;
    const WallNeighbourhood wall = wallNeighbourhood(particles, boundary, boundaryNeighbours, kernel, i);
    if (!wall.valid) continue;
    scratch.normal[i] = wall.normal;
    scratch.friction[i] = wall.friction;
    scratch.touching[i] = wall.nearest2 < contact2;
  }
}

void wallFrictionIteration(const ParticleStore& particles, const BoundaryParticles& boundary,
                           const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                           const std::vector<MaterialParams>& materials, Real dt, std::vector<Vec3>& current,
                           std::vector<Vec3>& base, WallFrictionSolveScratch& scratch) {
  const std::size_t n = particles.size();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& normal = scratch.normal[i];
    if (normal.squaredNorm() == 0) continue;
    Vec3 v = current[i];
    Vec3 change = Vec3::Zero();
    if (scratch.touching[i]) {  // inelastic contact: no approach within contactDistance
      const Real stop = std::max(Real(0), scratch.normalChange[i] - v.dot(normal));
      change += (stop - scratch.normalChange[i]) * normal;
      scratch.normalChange[i] = stop;
    }
    v += change;
    const Real normalAcceleration = wallNormalAcceleration(particles, boundary, boundaryNeighbours, kernel,
                                                           materials[particles.material[i]], i, normal);
    const Real capacity = scratch.friction[i] * (dt * normalAcceleration + scratch.normalChange[i]);
    const Vec3 tangential = v - v.dot(normal) * normal;
    Vec3 target = scratch.tangentialChange[i] - tangential;
    const Real size = target.norm();
    if (size > capacity) target *= (size > 0 ? capacity / size : Real(0));
    change += target - scratch.tangentialChange[i];
    scratch.tangentialChange[i] = target;
    current[i] += change;
    base[i] += change;
  }
}

}  // namespace silt

#include "silt/porous/drag.h"

#include <cmath>

namespace silt {

Real ergunCoefficient(Real porosity) { return Real(1.75) / std::sqrt(Real(150) * porosity * porosity * porosity); }

Real dragCoefficient(const MaterialParams& sand, Real waterDensity, Real waterViscosity, Real relativeSpeed) {
  const Real rootK = std::sqrt(sand.permeability);
  return waterViscosity / sand.permeability +
         ergunCoefficient(sand.porosity) * waterDensity * sand.porosity * relativeSpeed / rootK;  // (1)
}

void applyInterphaseDrag(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                         const std::vector<MaterialParams>& materials, Real waterDensity, Real waterViscosity, Real dt,
                         DragScratch& scratch) {
  const std::size_t n = particles.size();
  scratch.velocity.resize(n);
  scratch.weightSum.resize(n);
  scratch.momentumChange.resize(n);
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const MaterialIndex* mat = particles.material.data();
  // V_j W_ij beta_ij of the pair (water i, sand j): one expression, evaluated
  // alike from both sides, so that the shares of pass 2 sum to pass 1's change.
  auto pairWeight = [&](std::size_t i, std::size_t j) {
    const Real r = (x[i] - x[j]).norm();
    const Real speed = (v[i] - v[j]).norm();
    return (m[j] / rho[j]) * kernel.value(r) * dragCoefficient(materials[mat[j]], waterDensity, waterViscosity, speed);
  };

  // Pass 1, water: the exact relaxation towards the sand around it, held fixed.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.velocity[i] = v[i];
    scratch.weightSum[i] = 0;
    scratch.momentumChange[i].setZero();
    if (materials[mat[i]].isSand) continue;
    Real weightSum = 0;
    Vec3 weighted = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (!materials[mat[j]].isSand) continue;
      const Real w = pairWeight(i, j);
      weightSum += w;
      weighted += w * v[j];
    }
    if (!(weightSum > 0)) continue;
    const Vec3 sandVelocity = weighted / weightSum;
    const Real decay = std::exp(-weightSum / rho[i] * dt);
    scratch.velocity[i] = sandVelocity + decay * (v[i] - sandVelocity);
    scratch.weightSum[i] = weightSum;
    scratch.momentumChange[i] = m[i] * (scratch.velocity[i] - v[i]);
  }
  // Pass 2, sand: each gathers what its water neighbours lost, in their shares.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t j = 0; j < n; ++j) {
    if (!materials[mat[j]].isSand) continue;
    Vec3 gained = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(j); k < neighbours.end(j); ++k) {
      const std::uint32_t i = neighbours.index[k];
      if (materials[mat[i]].isSand || !(scratch.weightSum[i] > 0)) continue;
      gained -= (pairWeight(i, j) / scratch.weightSum[i]) * scratch.momentumChange[i];
    }
    scratch.velocity[j] = v[j] + gained / m[j];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) particles.velocity[i] = scratch.velocity[i];
}

}  // namespace silt

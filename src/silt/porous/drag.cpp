#include "silt/porous/drag.h"

#include <cmath>

namespace silt {

namespace {

// Pass 2 of both laws, sand: each sand particle j gathers what its water
// neighbours i lost, in the shares pairWeight(i, j) / weightSum_i of pass 1
// (the same expression from both sides, so the shares sum to the change).
// Then the new velocities replace the old. The sand's slots of momentumChange
// get what each sand particle received, and received(j, gained), which may
// change j's own columns only, says whether to count j (returns 0 or 1);
// the count is returned.
template <class PairWeight, class Received>
std::size_t giveToSand(ParticleStore& particles, const NeighbourLists& neighbours,
                       const std::vector<MaterialParams>& materials, PairWeight&& pairWeight, Received&& received,
                       DragScratch& scratch) {
  const std::size_t n = particles.size();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const MaterialIndex* mat = particles.material.data();
  std::size_t counted = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : counted)
  for (std::size_t j = 0; j < n; ++j) {
    if (!materials[mat[j]].isSand) continue;
    Vec3 gained = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(j); k < neighbours.end(j); ++k) {
      const std::uint32_t i = neighbours.index[k];
      if (materials[mat[i]].isSand || !(scratch.weightSum[i] > 0)) continue;
      gained -= (pairWeight(i, j) / scratch.weightSum[i]) * scratch.momentumChange[i];
    }
    scratch.velocity[j] = v[j] + gained / m[j];
    scratch.momentumChange[j] = gained;  // what the sand received (its own slot, unused by pass 1)
    counted += received(j, gained);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) particles.velocity[i] = scratch.velocity[i];
  return counted;
}

}  // namespace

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
  giveToSand(
      particles, neighbours, materials, pairWeight, [](std::size_t, const Vec3&) { return std::size_t(0); }, scratch);
}

Real criticalBedStress(const MaterialParams& sand, Real waterDensity, Real waterViscosity, Real gravity) {
  const double grainDensity = double(sand.restDensity) / (1 - double(sand.porosity));
  const double relative = grainDensity / double(waterDensity) - 1;
  const double nu = double(waterViscosity) / double(waterDensity);
  const double d = double(sand.grainDiameter);
  const double dimensionless = d * std::cbrt(double(gravity) * relative / (nu * nu));  // D*
  const double shields = 0.30 / (1 + 1.2 * dimensionless) + 0.055 * (1 - std::exp(-0.020 * dimensionless));
  return Real(shields * (grainDensity - double(waterDensity)) * double(gravity) * d);  // (5)
}

void applyBedShear(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                   const std::vector<MaterialParams>& materials, Real waterDensity, Real waterViscosity, Real gravity,
                   Real dt, DragScratch& scratch) {
  const std::size_t n = particles.size();
  scratch.velocity.resize(n);
  scratch.weightSum.resize(n);
  scratch.momentumChange.resize(n);
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const MaterialIndex* mat = particles.material.data();
  // V_j W_ij: the Shepard weight of sand j in the bed's velocity at water i.
  auto pairWeight = [&](std::size_t i, std::size_t j) { return (m[j] / rho[j]) * kernel.value((x[i] - x[j]).norm()); };

  // Pass 1, water: the skin friction (3) over its share (4) of the bed.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.velocity[i] = v[i];
    scratch.weightSum[i] = 0;
    scratch.momentumChange[i].setZero();
    if (materials[mat[i]].isSand) continue;
    Real weightSum = 0, friction = 0;  // friction: sum_j V_j W_ij C_f,j, for C_f's Shepard mean
    Vec3 weighted = Vec3::Zero(), normal = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (!materials[mat[j]].isSand) continue;
      const Vec3 xij = x[i] - x[j];
      const Real r = xij.norm();
      const Real w = pairWeight(i, j);
      weightSum += w;
      weighted += w * v[j];
      friction += w * materials[mat[j]].bedFriction;
      normal += (m[j] / rho[j]) * kernel.gradient(xij, r);
    }
    const Real normalLength = normal.norm();
    if (!(weightSum > 0) || !(normalLength > 0)) continue;
    const Vec3 unitNormal = normal / normalLength;
    const Vec3 relative = v[i] - weighted / weightSum;
    const Vec3 tangential = relative - relative.dot(unitNormal) * unitNormal;
    const Real speed = tangential.norm();
    const Real area = 2 * (m[i] / rho[i]) * normalLength;                 // (4)
    const Real k = area * waterDensity * (friction / weightSum) / m[i];  // 1/m
    // du/dt = -k |u| u, exactly: |u| -> |u| / (1 + k |u| dt), direction kept.
    const Vec3 change = tangential * (Real(1) / (Real(1) + k * speed * dt) - Real(1));
    scratch.velocity[i] = v[i] + change;
    scratch.weightSum[i] = weightSum;
    scratch.momentumChange[i] = m[i] * change;
  }
  // Shields (5), in the sand's pass: tau_j from the momentum j received, over its face.
  std::vector<Real>& threshold = scratch.criticalStress;
  threshold.assign(materials.size(), 0);
  for (std::size_t k = 0; k < materials.size(); ++k)
    if (materials[k].isSand) threshold[k] = criticalBedStress(materials[k], waterDensity, waterViscosity, gravity);
  auto entrain = [&](std::size_t j, const Vec3& received) -> std::size_t {
    if (received.isZero(0)) return 0;
    const Real face = std::cbrt((m[j] / rho[j]) * (m[j] / rho[j]));
    if (received.norm() / (dt * face) <= threshold[mat[j]]) return 0;
    particles.cohesion[j] = 0;
    particles.frictionCoefficient[j] = 0;
    return 1;
  };
  scratch.entrained = giveToSand(particles, neighbours, materials, pairWeight, entrain, scratch);
}

}  // namespace silt

#include "silt/granular/friction.h"

#include <algorithm>
#include <cmath>

#include "silt/granular/velocity_gradient.h"

namespace silt {
namespace {
Mat3 deviatoric(const Mat3& m) { return m - (m.trace() / Real(3)) * Mat3::Identity(); }
}  // namespace

Real shearStress(const Mat3& stress) { return deviatoric(stress).norm() / std::sqrt(Real(2)); }

Mat3 frictionalStress(const Mat3& strainRate, Real pressure, Real frictionCoefficient, Real cohesion) {
  const Mat3 shear = deviatoric(strainRate);
  const Real magnitude = shear.norm();
  if (magnitude < Real(1e-6)) return Mat3::Zero();
  const Real yield = frictionCoefficient * std::max(pressure, Real(0)) + cohesion;  // Mohr-Coulomb
  // ZB05 write -(...) D in their compression-positive convention; with
  // silt's tension-positive stress (docs/model.md) friction opposes
  // shear like a viscous stress, hence the + sign.
  return (yield * std::sqrt(Real(2) / Real(3)) / magnitude) * shear;
}

bool isRigid(const Mat3& strainRate, Real density, Real pressure, Real frictionCoefficient, Real cohesion,
             Real spacing, Real dt) {
  const Mat3 rigidStress = (density * spacing * spacing / dt) * strainRate;  // ZB05 sigma_r, tension positive
  return std::sqrt(Real(3)) * shearStress(rigidStress) < frictionCoefficient * pressure + cohesion;  // LD09 eq. 5
}

Real rigidTestMeanStress(Real ownPressure, Real interpolatedPressure, Real density, Real buoyancyDensity,
                         Real gravity, Real spacing) {
  const Real grainWeight = std::max(Real(0), density - buoyancyDensity) * gravity * spacing;
  return std::max({ownPressure, interpolatedPressure, grainWeight});
}

void applyGranularFriction(ParticleStore& particles, const NeighbourLists& neighbours,
                           const std::vector<MaterialParams>& materials, Real spacing, Real gravity, Real dt,
                           const GrainBuoyancy& buoyancy, GranularScratch& scratch) {
  const std::size_t n = particles.size();
  scratch.stress.resize(n);
  scratch.rigidStress.resize(n);
  scratch.velocityChange.resize(n);
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const MaterialIndex* mat = particles.material.data();
  neighbours.requireKernels("applyGranularFriction", n);

  // Pass 1: strain rate, rigid test, frictional stress (gather).
  // Dynamic: only sand (or the interface) works here, and the Morton order groups it,
  // so equal index ranges would be unequal work. Each iteration writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialParams& mi = materials[mat[i]];
    scratch.stress[i].setZero();
    scratch.rigidStress[i].setZero();
    particles.rigid[i] = 0;
    if (!mi.isSand) continue;
    Real pressureSum = 0, volumeSum = 0;  // Shepard interpolation of p over the sand, self included
    auto isSand = [&](std::size_t j) { return materials[mat[j]].isSand; };
    const Mat3 velocityGradient = sandVelocityGradient(
        i, v, x, m, rho, neighbours, isSand,
        [&](std::uint32_t j, const Vec3&, Real w, Real volume, const Vec3&) {
          const Real weight = volume * w;
          pressureSum += weight * (particles.pressure[j] - particles.porePressure[j]);
          volumeSum += weight;
        });
    const Mat3 strainRate = Real(0.5) * (velocityGradient + velocityGradient.transpose());
    scratch.rigidStress[i] = (rho[i] * spacing * spacing / dt) * strainRate;
    const Real mu = particles.frictionCoefficient[i], c = particles.cohesion[i];  // from S (porous/saturation_laws.h)
    // The yield test's mean stress: the interpolated pressure field where it
    // exceeds the particle's own, and at least the weight of one grain on its
    // footprint, the normal stress under a grain resting on others; the Tait
    // pressure of the top layers is zero (docs/model.md, "Static sand").
    const Real effectivePressure = particles.pressure[i] - particles.porePressure[i];  // Terzaghi; p_w = 0 unless "terzaghi"
    const Real buoyancyDensity = particles.saturation[i] >= buoyancy.saturation ? buoyancy.waterDensity : Real(0);
    const Real meanStress =
        rigidTestMeanStress(effectivePressure, pressureSum / volumeSum, rho[i], buoyancyDensity, gravity, spacing);
    if (isRigid(strainRate, rho[i], meanStress, mu, c, spacing, dt)) {
      particles.rigid[i] = 1;
      scratch.stress[i] = scratch.rigidStress[i];  // within the yield surface: what a static particle carries
    } else {
      scratch.stress[i] = frictionalStress(strainRate, effectivePressure, mu, c);
    }
    // Kept as sigma / rho^2, the form the divergence of pass 2 uses per pair.
    const Real invRho2 = Real(1) / (rho[i] * rho[i]);
    scratch.stress[i] *= invRho2;
    scratch.rigidStress[i] *= invRho2;
  }
  // Pass 2: the divergence of the frictional stress on flowing sand (symmetric form, docs/model.md).
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 acceleration = Vec3::Zero();
    if (materials[mat[i]].isSand && !particles.rigid[i]) {
      const Mat3& termI = scratch.stress[i];
      const Mat3& rigidTermI = scratch.rigidStress[i];
      Vec3 rigidAcceleration = Vec3::Zero();
      for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
        const std::uint32_t j = neighbours.index[k];
        if (j == i || !materials[mat[j]].isSand) continue;
        const Vec3 gradW = neighbours.kernelDerivative[k] * (x[i] - x[j]);
        acceleration += m[j] * (termI + scratch.stress[j]) * gradW;
        rigidAcceleration += m[j] * (rigidTermI + scratch.rigidStress[j]) * gradW;
      }
      // Friction may slow the deformation but not reverse it: at most the
      // acceleration of sigma_r, which cancels it in one step (docs/model.md).
      const Real limit = rigidAcceleration.norm(), magnitude = acceleration.norm();
      if (magnitude > limit) acceleration *= limit / magnitude;
    }
    scratch.velocityChange[i] = dt * acceleration;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) particles.velocity[i] += scratch.velocityChange[i];
}

}  // namespace silt

#include "silt/fluid/wcsph.h"

#include <algorithm>
#include <cmath>

#include "silt/fluid/density.h"
#include "silt/fluid/hydrostatic_start.h"
#include "silt/fluid/tait.h"

namespace silt {

void addWcsphPressureAccelerations(ParticleStore& particles, const NeighbourLists& neighbours,
                                   const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                                   const std::vector<MaterialParams>& materials) {
  const std::size_t n = particles.size();
  const Vec3* x = particles.position.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const Real* p = particles.pressure.data();
  const MaterialIndex* mat = particles.material.data();
  neighbours.requireKernels("addWcsphPressureAccelerations", n);
  boundaryNeighbours.requireKernels("addWcsphPressureAccelerations", n);
  const Real* dW = neighbours.kernelDerivative.data();
  const Real* dWb = boundaryNeighbours.kernelDerivative.data();

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    const MaterialParams& mi = materials[mat[i]];
    const Real deltaI = rho[i] / m[i];
    const Real pressureTermI = p[i] / (deltaI * deltaI);
    const Real fractionI = massFraction(mi, m[i]);
    Vec3 pressureForce = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (j == i) continue;
      const Vec3 gradW = dW[k] * (xi - x[j]);
      const Real deltaJ = rho[j] / m[j];
      // A pair with a partly absorbed water particle acts as that fraction of
      // a pair (symmetric, so momentum holds): a light particle counts fully
      // in the number density, and unscaled its acceleration would be 1/f
      // times a full one's (docs/model.md, "Light water particles").
      const Real pairFraction = std::min(fractionI, massFraction(materials[mat[j]], m[j]));
      pressureForce -= pairFraction * (pressureTermI + p[j] / (deltaJ * deltaJ)) * gradW;
    }
    Vec3 acceleration = pressureForce / m[i];
    // The wall pressure p_b is extrapolated from the fluid (Adami 2012), rho_b = rho_0.
    const Real rho0 = particleRestDensity(mi, m[i]);
    const Real invRho0Squared = Real(1) / (rho0 * rho0);
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      const Vec3 gradW = dWb[k] * (xi - boundary.position[b]);
      const Real psi = rho0 * boundary.volume[b];
      acceleration -= psi * (p[i] / (rho[i] * rho[i]) + boundary.pressure[b] * invRho0Squared) * gradW;
    }
    particles.acceleration[i] += acceleration;
  }
}

Real WcsphSolver::timeStepLimit(Real smoothingLength, Real cfl, Real maxSpeed) const {
  return cfl * smoothingLength / (speedOfSound_ + maxSpeed);  // BT07 eq. 7
}

void WcsphSolver::prepareStart(ParticleStore& particles, const std::vector<Vec3>& walls, const Vec3& gravity, Real spacing,
                               const std::vector<MaterialParams>&) {
  // Only the pressure (frame 0 shows it; the first step recomputes it from the
  // density). Starting the bodies compressed to the Tait density of their
  // weight took the tank's acoustic ringing away, but left the deep layers
  // 3.4 % over rho g d at 1 cm (CHANGELOG.md).
  setHydrostaticPressure(particles, walls, gravity, spacing);
}

void WcsphSolver::computeDensity(FluidSystem& s, Real, PressureSolveReport&) {
  silt::computeDensity(s.particles, s.neighbours, s.boundary, s.boundaryNeighbours, s.materials);
}

void WcsphSolver::addPressureAccelerations(FluidSystem& s, Real, PressureSolveReport&) {
  computePressure(s.particles, s.materials);
  extrapolateBoundaryPressure(s.boundary, s.particles.position, s.particles.density, s.particles.pressure,
                              s.boundaryToFluid, s.kernel, s.gravity);
  addWcsphPressureAccelerations(s.particles, s.neighbours, s.boundary, s.boundaryNeighbours, s.materials);
}

}  // namespace silt

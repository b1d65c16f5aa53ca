#include "silt/fluid/non_pressure_forces.h"

#include <algorithm>
#include <cmath>

#include "silt/core/laplacian_weight.h"
#include "silt/fluid/viscosity_solver.h"

namespace silt {

void computeNonPressureAccelerations(ParticleStore& particles, const NeighbourLists& neighbours,
                                     const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                                     const std::vector<MaterialParams>& materials,
                                     const NonPressureForceParams& params) {
  const std::size_t n = particles.size();
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const Real* nuOf = particles.viscosity.data();
  const MaterialIndex* mat = particles.material.data();
  const Real h = params.smoothingLength;
  const Real epsilon = laplacianEpsilon(h);  // keeps 1/r^2 finite (docs/model.md)
  const Real alphaTerm = 2 * params.artificialViscosity * h * params.speedOfSound;
  neighbours.requireKernels("computeNonPressureAccelerations", n);
  boundaryNeighbours.requireKernels("computeNonPressureAccelerations", n);
  const Real* dW = neighbours.kernelDerivative.data();
  const Real* dWb = boundaryNeighbours.kernelDerivative.data();

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i], vi = v[i];
    Vec3 viscous = Vec3::Zero();
    Vec3 artificial = Vec3::Zero();
    const bool sandI = materials[mat[i]].isSand;
    const Real nuI = nuOf[i], rhoI = rho[i];
    // Both terms are written without a branch on the pair: whether a pair
    // approaches is random over the pairs. i's own slot has xij = 0 and so a
    // zero gradient: it adds nothing. With the viscosity solved implicitly and
    // no artificial viscosity there is no pair term.
    const bool pairTerms = params.laplacianViscosity || alphaTerm > 0;
    for (std::uint32_t k = neighbours.begin(i); pairTerms && k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      const Vec3 xij = xi - x[j];
      const Real vDotX = (vi - v[j]).dot(xij);
      const Real r2 = xij.squaredNorm();
      const Vec3 gradW = dW[k] * xij;
      const Real invR2 = Real(1) / (r2 + epsilon);
      // Laplacian viscosity with the pair's kinematic viscosity (per phase),
      // nu_ij V_j (v_ij . x_ij) / (r^2 + eps) grad W with V_j = m_j / rho_j
      // (the number density of Solenthaler & Pajarola 2008).
      if (params.laplacianViscosity) {
        const Real nu = pairViscosity(nuI, sandI, nuOf[j], materials[mat[j]].isSand);
        viscous += (nu * m[j] / rho[j]) * (vDotX * invR2) * gradW;
      }
      // Artificial viscosity on approaching pairs only (BT07 eq. 11):
      // Pi_ij = -nu_a (v_ij.x_ij) / (r^2 + eps h^2), nu_a = 2 alpha h c / (rho_i + rho_j).
      const Real pi = -alphaTerm / (rhoI + rho[j]) * std::min(vDotX, Real(0)) * invR2;
      artificial -= m[j] * pi * gradW;
    }
    Vec3 acceleration = kViscosityFactor * viscous + artificial + params.gravity;

    // Wall friction on approaching particles, Akinci 2012 eq. 11, with the
    // wall sample as a frozen particle of mass Psi_b = rho_0 V_b.
    const Real rho0 = particleRestDensity(materials[particles.material[i]], m[i]);
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      const Real sigma = boundary.friction[b];
      if (sigma <= 0) continue;
      const Vec3 xib = xi - boundary.position[b];
      const Real approach = vi.dot(xib);
      if (approach >= 0) continue;
      const Real r2 = xib.squaredNorm();
      const Vec3 gradW = dWb[k] * xib;
      const Real nu = sigma * h * params.speedOfSound / (2 * rho[i]);
      const Real pi = -nu * approach / (r2 + epsilon);
      acceleration -= rho0 * boundary.volume[b] * pi * gradW;
    }
    particles.acceleration[i] = acceleration;
  }
}

}  // namespace silt

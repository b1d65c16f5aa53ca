#include "silt/fluid/forces.h"

#include <algorithm>
#include <cmath>

namespace silt {
namespace {
// m / m_particle, at most 1: below 1 only for water that sand has partly absorbed.
inline Real massFraction(const MaterialParams& material, Real mass) {
  return mass < material.particleMass ? mass / material.particleMass : Real(1);
}
}  // namespace

void computeFluidAccelerations(ParticleStore& particles, const NeighbourLists& neighbours,
                               const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                               const CubicSplineKernel& kernel, const std::vector<MaterialParams>& materials,
                               const ForceParams& params) {
  const std::size_t n = particles.size();
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const Real* p = particles.pressure.data();
  const MaterialIndex* mat = particles.material.data();
  const Real h = params.smoothingLength;
  const Real epsilon = Real(0.01) * h * h;  // keeps 1/r^2 finite (docs/model.md)
  const Real alphaTerm = 2 * params.artificialViscosity * h * params.speedOfSound;
  constexpr Real kViscosityFactor = 2 * (3 + 2);  // 2(d + 2), d = 3 (Monaghan 2005 eq. 6.5)

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i], vi = v[i];
    const MaterialParams& mi = materials[mat[i]];
    // Number density delta = rho / m (Solenthaler & Pajarola 2008): the
    // pressure force -sum_j (p_i/delta_i^2 + p_j/delta_j^2) grad W_ij / m_i is
    // pairwise antisymmetric, and equals BT07 eq. 5 for equal masses.
    const Real deltaI = rho[i] / m[i];
    const Real pressureTermI = p[i] / (deltaI * deltaI);
    const Real fractionI = massFraction(mi, m[i]);
    Vec3 pressureForce = Vec3::Zero();
    Vec3 viscous = Vec3::Zero();
    Vec3 artificial = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (j == i) continue;
      const Vec3 xij = xi - x[j];
      const Real r2 = xij.squaredNorm();
      const Vec3 gradW = kernel.gradient(xij, std::sqrt(r2));
      const Real deltaJ = rho[j] / m[j];
      // A pair with a partly absorbed water particle acts as that fraction of
      // a pair (symmetric, so momentum holds): a light particle counts fully
      // in the number density, and unscaled its acceleration would be 1/f
      // times a full one's (docs/model.md, "Light water particles").
      const Real pairFraction = std::min(fractionI, massFraction(materials[mat[j]], m[j]));
      pressureForce -= pairFraction * (pressureTermI + p[j] / (deltaJ * deltaJ)) * gradW;
      // Laplacian viscosity with the pair-mean kinematic viscosity.
      const Real nu = Real(0.5) * (particles.viscosity[i] + particles.viscosity[j]);
      const Real vDotX = (vi - v[j]).dot(xij);
      viscous += (nu / deltaJ) * (vDotX / (r2 + epsilon)) * gradW;
      // Artificial viscosity on approaching pairs only (BT07 eq. 11):
      // Pi_ij = -nu_a (v_ij.x_ij) / (r^2 + eps h^2), nu_a = 2 alpha h c / (rho_i + rho_j).
      if (alphaTerm > 0 && vDotX < 0) {
        const Real pi = -alphaTerm / (rho[i] + rho[j]) * vDotX / (r2 + epsilon);
        artificial -= m[j] * pi * gradW;
      }
    }
    Vec3 acceleration = pressureForce / m[i] + kViscosityFactor * viscous + artificial + params.gravity;

    // Boundary pressure: the symmetric pair force with the wall sample as a
    // frozen particle of volume V_b (Akinci 2012 eq. 10 with Psi_b = rho_0 V_b)
    // and the wall pressure extrapolated from the fluid (Adami 2012), rho_b = rho_0.
    // Friction: Akinci eq. 11.
    const Real rho0 = particleRestDensity(mi, m[i]);
    const Real invRho0Squared = Real(1) / (rho0 * rho0);
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      const Vec3 xib = xi - boundary.position[b];
      const Real r2 = xib.squaredNorm();
      const Vec3 gradW = kernel.gradient(xib, std::sqrt(r2));
      const Real psi = rho0 * boundary.volume[b];
      acceleration -= psi * (p[i] / (rho[i] * rho[i]) + boundary.pressure[b] * invRho0Squared) * gradW;
      const Real approach = vi.dot(xib);
      const Real sigma = boundary.friction[b];
      if (sigma > 0 && approach < 0) {
        const Real nu = sigma * h * params.speedOfSound / (2 * rho[i]);
        const Real pi = -nu * approach / (r2 + epsilon);
        acceleration -= psi * pi * gradW;
      }
    }
    particles.acceleration[i] = acceleration;
  }
}

}  // namespace silt

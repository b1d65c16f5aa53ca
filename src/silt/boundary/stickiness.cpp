#include "silt/boundary/stickiness.h"

#include <cmath>

namespace silt {

void applyStickiness(ParticleStore& particles, const BoundaryParticles& boundary,
                     const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                     const std::vector<MaterialParams>& materials, Real stickDistance, Real dt) {
  const std::size_t n = particles.size();
  // Dynamic: only sand (or the interface) works here, and the Morton order groups it,
  // so equal index ranges would be unequal work. Each iteration writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialParams& mi = materials[particles.material[i]];
    if (!mi.isSand || mi.law.cohesionWet <= 0) continue;
    const Vec3 xi = particles.position[i];
    Real nearest = stickDistance, peak = 0;
    Vec3 away = Vec3::Zero();  // -sum_b V_b grad W_ib over sticky samples: points out of the wall
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      if (boundary.stickiness[b] <= 0) continue;
      const Vec3 xib = xi - boundary.position[b];
      const Real r = xib.norm();
      away -= boundary.volume[b] * kernel.gradient(xib, r);
      if (r < nearest) {
        nearest = r;
        peak = boundary.stickiness[b];
      }
    }
    const Real awayNorm = away.norm();
    if (peak <= 0 || awayNorm <= 0) continue;
    // Saturation-guided strength (docs/model.md): c(S)/c_wet, 1 at S'.
    const Real strength = std::min(Real(1), particles.cohesion[i] / mi.law.cohesionWet);
    const Real kStick = 4 * peak / stickDistance * strength;
    const Real d = nearest;
    particles.velocity[i] -= (dt * kStick * d * (1 - d / stickDistance) / awayNorm) * away;
  }
}

}  // namespace silt

#include "silt/boundary/wall_repulsion.h"

#include <cmath>

namespace silt {

void applyWallRepulsion(ParticleStore& particles, const BoundaryParticles& boundary,
                        const NeighbourLists& boundaryNeighbours, const std::vector<MaterialParams>& materials,
                        Real spacing, Real speedOfSound) {
  const Real r0 = spacing, r0Squared = r0 * r0;
  const Real strength = Real(0.4) * speedOfSound * speedOfSound / r0;
  const std::size_t n = particles.size();
  const Vec3* x = particles.position.data();
  const Vec3* xb = boundary.position.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (materials[particles.material[i]].isSand) continue;
    Vec3 push = Vec3::Zero();
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const Vec3 d = x[i] - xb[boundaryNeighbours.index[k]];
      const Real r2 = d.squaredNorm();
      if (r2 >= r0Squared || r2 <= Real(1e-20)) continue;
      const Real r = std::sqrt(r2), gap = Real(1) - r / r0;
      push += (strength * gap * gap / r) * d;
    }
    particles.acceleration[i] += push;
  }
}

}  // namespace silt

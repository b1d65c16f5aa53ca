#include "silt/boundary/boundary_particles.h"

namespace silt {

void finalizeBoundary(BoundaryParticles& boundary, const CubicSplineKernel& kernel, const Vec3& origin,
                      const Vec3& extent) {
  boundary.grid.build(boundary.position, origin, extent, kernel.supportRadius());
  const std::size_t n = boundary.size();
  boundary.volume.resize(n, Real(0));
  const Real radius2 = kernel.supportRadius() * kernel.supportRadius();
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < n; ++b) {
    if (boundary.volume[b] > 0) continue;
    const Vec3 xb = boundary.position[b];
    Real sum = 0;
    boundary.grid.forEachCandidate(xb, [&](std::uint32_t k) {
      const Real r2 = (xb - boundary.position[k]).squaredNorm();
      if (r2 < radius2) sum += kernel.value(std::sqrt(r2));
    });
    boundary.volume[b] = Real(1) / sum;  // sum >= W(0) > 0: the sample itself is counted
  }
}

}  // namespace silt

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
    boundary.grid.forEachCandidate(xb, [&](std::uint32_t, const Vec3& xk) {
      const Real r2 = (xb - xk).squaredNorm();
      if (r2 < radius2) sum += kernel.value(std::sqrt(r2));
    });
    boundary.volume[b] = Real(1) / sum;  // sum >= W(0) > 0: the sample itself is counted
  }
}

void extrapolateBoundaryPressure(BoundaryParticles& boundary, const std::vector<Vec3>& fluidPosition,
                                 const std::vector<Real>& fluidDensity, const std::vector<Real>& fluidPressure,
                                 const NeighbourLists& boundaryToFluid, const CubicSplineKernel& kernel,
                                 const Vec3& gravity) {
  const std::size_t n = boundary.size();
  boundary.pressure.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < n; ++b) {
    const Vec3 xb = boundary.position[b];
    Real weight = 0, pressureSum = 0, hydrostatic = 0;
    for (std::uint32_t k = boundaryToFluid.begin(b); k < boundaryToFluid.end(b); ++k) {
      const std::uint32_t f = boundaryToFluid.index[k];
      const Vec3 xbf = xb - fluidPosition[f];
      const Real w = kernel.value(xbf.norm());
      weight += w;
      pressureSum += fluidPressure[f] * w;
      hydrostatic += fluidDensity[f] * gravity.dot(xbf) * w;
    }
    boundary.pressure[b] = weight > 0 ? std::max(Real(0), (pressureSum + hydrostatic) / weight) : Real(0);
  }
}

}  // namespace silt

#include "silt/fluid/density.h"

#include <cmath>

namespace silt {

void computeDensity(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                    const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                    const std::vector<MaterialParams>& materials) {
  const std::size_t n = particles.size();
  const Vec3* x = particles.position.data();
  const Vec3* xb = boundary.position.data();
  const Real* vb = boundary.volume.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    Real numberDensity = 0;  // sum_j W_ij, self included
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k)
      numberDensity += kernel.value((xi - x[neighbours.index[k]]).norm());
    Real boundaryVolume = 0;  // sum_b V_b W_ib
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      boundaryVolume += vb[b] * kernel.value((xi - xb[b]).norm());
    }
    particles.density[i] =
        particles.mass[i] * numberDensity + particleRestDensity(materials[particles.material[i]], particles.mass[i]) * boundaryVolume;
  }
}

}  // namespace silt

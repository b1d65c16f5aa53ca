#include "silt/fluid/density.h"

namespace silt {

void computeDensity(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                    const NeighbourLists& boundaryNeighbours, const std::vector<MaterialParams>& materials) {
  const std::size_t n = particles.size();
  const Real* vb = boundary.volume.data();
  neighbours.requireKernels("computeDensity", n);
  boundaryNeighbours.requireKernels("computeDensity", n);
  const Real* w = neighbours.kernelValue.data();
  const Real* wb = boundaryNeighbours.kernelValue.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Real numberDensity = 0;  // sum_j W_ij, self included
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) numberDensity += w[k];
    Real boundaryVolume = 0;  // sum_b V_b W_ib
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k)
      boundaryVolume += vb[boundaryNeighbours.index[k]] * wb[k];
    particles.density[i] =
        particles.mass[i] * numberDensity + particleRestDensity(materials[particles.material[i]], particles.mass[i]) * boundaryVolume;
  }
}

}  // namespace silt

#include "silt/fluid/xsph.h"

namespace silt {

void applyXsph(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
               Real epsilon, std::vector<Vec3>& scratch) {
  const std::size_t n = particles.size();
  scratch.resize(n);
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 correction = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      const Real rhoMean = Real(0.5) * (particles.density[i] + particles.density[j]);
      correction += (particles.mass[j] / rhoMean) * kernel.value((x[i] - x[j]).norm()) * (v[j] - v[i]);
    }
    scratch[i] = v[i] + epsilon * correction;
  }
  particles.velocity.swap(scratch);
}

}  // namespace silt

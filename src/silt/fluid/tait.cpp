#include "silt/fluid/tait.h"

namespace silt {

void computePressure(ParticleStore& particles, const std::vector<MaterialParams>& materials) {
  const std::size_t n = particles.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialParams& m = materials[particles.material[i]];
    particles.pressure[i] = taitPressure(particles.density[i], particleRestDensity(m, particles.mass[i]), m.taitStiffness);
  }
}

}  // namespace silt

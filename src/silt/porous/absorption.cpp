#include "silt/porous/absorption.h"

#include <cmath>

#include "silt/porous/pore_pressure.h"

namespace silt {

std::size_t absorbWater(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                        const std::vector<MaterialParams>& materials, const AbsorptionParams& params, Real dt,
                        std::vector<char>& remove, AbsorptionScratch& scratch) {
  const std::size_t n = particles.size();
  if (params.waterMaterial < 0) {
    remove.assign(n, 0);
    return 0;
  }
  const MaterialIndex water = MaterialIndex(params.waterMaterial);
  // Zeroed in the first pass below, in parallel, rather than by seven serial
  // fills of n values each step.
  remove.resize(n);
  scratch.fluidLimit.resize(n);
  scratch.sandLimit.resize(n);
  scratch.exactRatio.resize(n);
  scratch.given.resize(n);
  scratch.gain.resize(n);
  scratch.momentumGain.resize(n);
  const MaterialIndex* mat = particles.material.data();
  const Vec3* x = particles.position.data();
  const double w0 = kernel.valueAtZero();
  auto capacity = [&](std::size_t i) {
    const MaterialParams& m = materials[mat[i]];
    return std::max(0.0, double(params.waterDensity) * m.porosity * params.bulkVolume - particles.storedWater[i]);
  };
  // R_ai = k_abs dt max(0, 1 - S_i) (W_ai / W(0)) m_a, the same from either side;
  // k_abs dt = 1 for saturated sand with refillSaturated (absorption.h), then
  // the pores' room caps it.
  auto request = [&](std::size_t a, std::size_t i) -> double {
    const MaterialParams& m = materials[mat[i]];
    const double s = double(particles.saturation[i]);
    const double unsaturated = std::max(0.0, 1.0 - s);
    const double rateTimesStep =
        params.refillSaturated && s >= double(kSaturatedPores) ? 1.0 : double(m.absorptionRate) * dt;
    return rateTimesStep * unsaturated * kernel.value((x[a] - x[i]).norm()) / w0 * double(particles.mass[a]);
  };
  auto isSand = [&](std::uint32_t j) { return materials[mat[j]].isSand; };
  // Only particles at the water-sand interface take part; the neighbour lists
  // are symmetric, so a particle without a neighbour of the other phase has
  // nothing to give or take, and passes 1-4 skip it.
  scratch.interface.resize(n);
  // Dynamic: only sand (or the interface) works here, and the Morton order groups it,
  // so equal index ranges would be unequal work. Each iteration writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    remove[i] = 0;
    scratch.fluidLimit[i] = scratch.sandLimit[i] = scratch.exactRatio[i] = scratch.given[i] = scratch.gain[i] = 0;
    scratch.momentumGain[i].setZero();
    char touches = 0;
    const bool sand = isSand(std::uint32_t(i)), fluid = mat[i] == water;
    if (sand || fluid)
      for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i) && !touches; ++k) {
        const std::uint32_t j = neighbours.index[k];
        touches = sand ? mat[j] == water : isSand(j);
      }
    scratch.interface[i] = touches;
  }

  // Pass 1, per water particle: it cannot give more than it has.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    if (!scratch.interface[a] || mat[a] != water) continue;
    double sum = 0;
    for (std::uint32_t k = neighbours.begin(a); k < neighbours.end(a); ++k)
      if (const std::uint32_t i = neighbours.index[k]; isSand(i)) sum += request(a, i);
    scratch.fluidLimit[a] = sum > particles.mass[a] ? particles.mass[a] / sum : 1.0;
  }
  // Pass 2, per sand particle: it cannot take more than its pores hold.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch.interface[i] || !materials[mat[i]].isSand) continue;
    double sum = 0;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k)
      if (const std::uint32_t a = neighbours.index[k]; mat[a] == water) sum += scratch.fluidLimit[a] * request(a, i);
    const double cap = capacity(i);
    scratch.sandLimit[i] = sum > cap ? cap / sum : 1.0;
  }
  // Pass 3, per water particle: its new mass. exactRatio rescales the
  // transfers so that the sand gains exactly what the float mass lost; a
  // particle left under the minimum gives all it has and is removed.
  std::size_t flagged = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : flagged)
  for (std::size_t a = 0; a < n; ++a) {
    if (!scratch.interface[a] || mat[a] != water) continue;
    double given = 0;
    for (std::uint32_t k = neighbours.begin(a); k < neighbours.end(a); ++k)
      if (const std::uint32_t i = neighbours.index[k]; isSand(i))
        given += scratch.fluidLimit[a] * scratch.sandLimit[i] * request(a, i);
    if (given <= 0) continue;
    scratch.given[a] = given;
    const double before = particles.mass[a];
    const Real after = Real(before - given);
    if (after < params.minimumMass) {
      scratch.exactRatio[a] = before / given;
      remove[a] = 1;
      ++flagged;
    } else {
      scratch.exactRatio[a] = (before - double(after)) / given;
    }
  }
  // Pass 4, per sand particle: gather the water and its momentum.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch.interface[i] || !materials[mat[i]].isSand) continue;
    double gain = 0;
    Vec3d momentum = Vec3d::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t a = neighbours.index[k];
      if (mat[a] != water || scratch.exactRatio[a] == 0) continue;
      const double g = scratch.exactRatio[a] * scratch.fluidLimit[a] * scratch.sandLimit[i] * request(a, i);
      gain += g;
      momentum += g * particles.velocity[a].cast<double>();
    }
    scratch.gain[i] = gain;
    scratch.momentumGain[i] = momentum;
  }
  // Apply: water loses mass (velocity unchanged), sand gains mass and momentum.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (mat[i] == water && scratch.exactRatio[i] > 0 && !remove[i]) {
      particles.mass[i] = Real(double(particles.mass[i]) - scratch.given[i]);  // the float value of pass 3
    } else if (materials[mat[i]].isSand && scratch.gain[i] > 0) {
      const double m = particles.mass[i];
      particles.velocity[i] =
          ((m * particles.velocity[i].cast<double>() + scratch.momentumGain[i]) / (m + scratch.gain[i])).cast<Real>();
      particles.storedWater[i] += scratch.gain[i];
      particles.mass[i] = Real(m + scratch.gain[i]);
    }
  }
  return flagged;
}

}  // namespace silt

#include "silt/porous/emission.h"

#include <cmath>

namespace silt {
namespace {
// The sand colour field below which a particle is on the surface (docs/model.md
// sec. 6.6); inside the lattice, sum_j V_j W_ij is 1 (partition of unity).
constexpr Real kSurfaceColour = Real(0.75);
// No birth closer than this (in dx) to another particle or a wall sample.
constexpr Real kClearance = Real(0.75);
// A light water particle this close (in dx) to the birth place is topped up instead.
constexpr Real kMergeRange = Real(0.8);
}  // namespace

EmissionResult emitWater(ParticleStore& particles, const NeighbourLists& neighbours,
                         const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                         const CubicSplineKernel& kernel, const std::vector<MaterialParams>& materials,
                         const EmissionParams& params, const std::vector<char>& leaving, EmissionScratch& scratch) {
  const std::size_t n = particles.size();
  // Set in pass 1, in parallel, rather than by ten serial fills of n values
  // each step.
  scratch.excess.resize(n);
  scratch.candidate.resize(n);
  scratch.outward.resize(n);
  scratch.shareWeight.resize(n);
  scratch.available.resize(n);
  scratch.fired.resize(n);
  scratch.fraction.resize(n);
  scratch.mergeTarget.resize(n);
  scratch.taken.resize(n);
  scratch.momentum.resize(n);
  scratch.spawns.clear();
  EmissionResult result;
  const Vec3* x = particles.position.data();
  const MaterialIndex* mat = particles.material.data();
  const Real volume = params.bulkVolume, dx = params.spacing;
  auto isSand = [&](std::size_t i) { return materials[mat[i]].isSand; };

  // Pass 1: excess above S = 1, and the surface candidates with their outward normal.
  bool anyCandidate = false;
  // Dynamic: only sand (or the interface) works here, and the Morton order groups it,
  // so equal index ranges would be unequal work. Each iteration writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256) reduction(|| : anyCandidate)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.excess[i] = scratch.available[i] = scratch.fraction[i] = scratch.taken[i] = 0;
    scratch.candidate[i] = scratch.fired[i] = 0;
    scratch.shareWeight[i] = 0;
    scratch.mergeTarget[i] = -1;
    scratch.momentum[i].setZero();
    if (!isSand(i)) continue;
    const MaterialParams& m = materials[mat[i]];
    const double capacity = double(params.waterDensity) * m.porosity * volume;
    scratch.excess[i] = std::max(0.0, particles.storedWater[i] - capacity);
    if (particles.saturation[i] <= 1 + m.emissionThreshold) continue;
    // Colour field of sand and walls together: water may leave only where neither is.
    Real colour = 0;
    Vec3 gradient = Vec3::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (!isSand(j)) continue;
      const Vec3 xij = x[i] - x[j];
      const Real r = xij.norm();
      colour += volume * kernel.value(r);
      if (j != i) gradient += volume * kernel.gradient(xij, r);
    }
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      const Vec3 xib = x[i] - boundary.position[b];
      const Real r = xib.norm();
      colour += boundary.volume[b] * kernel.value(r);
      gradient += boundary.volume[b] * kernel.gradient(xib, r);
    }
    const Real norm = gradient.norm();
    if (colour >= kSurfaceColour || norm <= 0) continue;
    scratch.candidate[i] = 1;
    scratch.outward[i] = -gradient / norm;  // grad c points into the sand
    anyCandidate = true;
  }
  if (!anyCandidate) return result;

  // Pass 2: each donor splits its excess over the candidates near it, by W.
#pragma omp parallel for schedule(static)
  for (std::size_t j = 0; j < n; ++j) {
    if (scratch.excess[j] <= 0) continue;
    Real weight = 0;
    for (std::uint32_t k = neighbours.begin(j); k < neighbours.end(j); ++k)
      if (const std::uint32_t i = neighbours.index[k]; scratch.candidate[i]) weight += kernel.value((x[i] - x[j]).norm());
    scratch.shareWeight[j] = weight;
  }
  // The share of donor j offered to candidate i: excess_j W_ij / sum_k W_kj.
  auto offer = [&](std::size_t i, std::uint32_t j) {
    return scratch.excess[j] * double(kernel.value((x[i] - x[j]).norm())) / double(scratch.shareWeight[j]);
  };
  // Pass 3: what each candidate can gather (gather).
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch.candidate[i]) continue;
    double sum = 0;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k)
      if (const std::uint32_t j = neighbours.index[k]; scratch.excess[j] > 0 && scratch.shareWeight[j] > 0)
        sum += offer(i, j);
    scratch.available[i] = sum;
  }

  // Pass 4 (serial, in particle order, so the result does not depend on the
  // thread count): where a particle is born, or which light water particle
  // is topped up; how much each candidate takes (exact in float).
  std::vector<Real>& massBefore = scratch.massBefore;  // of a merge target, per merge, for the momentum pass
  std::vector<std::size_t>& order = scratch.order;      // the fired candidates, in particle order
  massBefore.clear();
  order.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch.candidate[i] || scratch.available[i] <= 0) continue;
    const Vec3 birth = x[i] + dx * scratch.outward[i];
    int merge = -1;
    Real mergeDistance = kMergeRange * dx;
    bool blocked = false;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i) && !blocked; ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (j == i || (j < leaving.size() && leaving[j])) continue;
      const Real d = (x[j] - birth).norm();
      const bool lightWater = int(mat[j]) == params.waterMaterial && particles.mass[j] < params.waterMass;
      if (lightWater && d < mergeDistance) {
        merge = int(j);
        mergeDistance = d;
      } else if (d < kClearance * dx && !lightWater) {
        blocked = true;
      }
    }
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i) && !blocked; ++k)
      blocked = (boundary.position[boundaryNeighbours.index[k]] - birth).norm() < kClearance * dx;
    for (const Spawn& s : scratch.spawns)
      if ((s.position - birth).norm() < kClearance * dx) blocked = true;
    if (blocked && merge < 0) continue;
    if (merge >= 0) {
      const Real before = particles.mass[merge];
      const double wanted = std::min(scratch.available[i], double(params.waterMass) - double(before));
      const Real after = Real(double(before) + wanted);
      const double exact = double(after) - double(before);
      if (exact <= 0) continue;
      particles.mass[merge] = after;
      scratch.mergeTarget[i] = merge;
      scratch.taken[i] = exact;
      massBefore.push_back(before);
      ++result.merged;
    } else {
      if (scratch.available[i] < double(params.waterMass)) continue;
      scratch.taken[i] = double(params.waterMass);
      scratch.spawns.push_back({birth, Vec3::Zero(), params.waterMass});
      ++result.spawned;
    }
    scratch.fired[i] = 1;
    scratch.fraction[i] = scratch.taken[i] / scratch.available[i];
    result.mass += scratch.taken[i];
    order.push_back(i);
  }
  if (order.empty()) return result;

  // Pass 5: donors give what the fired candidates took; the candidates gather
  // the donors' momentum (gathers, the same offers from both sides).
#pragma omp parallel for schedule(static)
  for (std::size_t j = 0; j < n; ++j) {
    if (scratch.excess[j] <= 0 || scratch.shareWeight[j] <= 0) continue;
    double loss = 0;
    for (std::uint32_t k = neighbours.begin(j); k < neighbours.end(j); ++k)
      if (const std::uint32_t i = neighbours.index[k]; scratch.fired[i]) loss += offer(i, j) * scratch.fraction[i];
    if (loss <= 0) continue;
    const double stored = particles.storedWater[j] - loss;
    particles.mass[j] += Real(stored - particles.storedWater[j]);
    particles.storedWater[j] = stored;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch.fired[i]) continue;
    Vec3d momentum = Vec3d::Zero();
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k)
      if (const std::uint32_t j = neighbours.index[k]; scratch.excess[j] > 0 && scratch.shareWeight[j] > 0)
        momentum += (offer(i, j) * scratch.fraction[i]) * particles.velocity[j].cast<double>();
    scratch.momentum[i] = momentum;
  }
  // Pass 6 (serial, same order): velocities of the new and topped-up water.
  std::size_t spawn = 0, merged = 0;
  for (const std::size_t i : order) {
    if (const int t = scratch.mergeTarget[i]; t >= 0) {
      const double before = massBefore[merged++];
      const Vec3d v = (before * particles.velocity[t].cast<double>() + scratch.momentum[i]) / (before + scratch.taken[i]);
      particles.velocity[t] = v.cast<Real>();
    } else {
      scratch.spawns[spawn++].velocity = (scratch.momentum[i] / scratch.taken[i]).cast<Real>();
    }
  }
  return result;
}

}  // namespace silt

#include "silt/porous/darcy.h"

#include <cmath>
#include <limits>

#include "silt/core/laplacian_weight.h"
#include "silt/core/ordered_sum.h"

namespace silt {
namespace {
// Below this saturation a particle counts as dry: it neither gives nor, with
// only dry neighbours, receives. The explicit exchange would otherwise move
// a wetting front by a kernel radius every step, carrying amounts of order
// S^steps; those amounts are physically nothing, and keeping them made every
// particle of a pile "wet" within one frame, so the whole pile paid for the
// exchange. Pairs with a donor above it are untouched (k_r = S upwind).
constexpr Real kDrySaturation = Real(1e-6);
}  // namespace

Real updateMaterialLaws(ParticleStore& particles, const std::vector<MaterialParams>& materials, Real waterDensity,
                        Real bulkVolume) {
  const std::size_t n = particles.size();
  Real wettest = 0;
#pragma omp parallel for schedule(static) reduction(max : wettest)
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialParams& m = materials[particles.material[i]];
    if (!m.isSand) {
      particles.saturation[i] = 0;
      particles.cohesion[i] = 0;
      particles.frictionCoefficient[i] = 0;
      particles.viscosity[i] = m.kinematicViscosity;
      continue;
    }
    const Real s = Real(particles.storedWater[i] / (double(waterDensity) * m.porosity * bulkVolume));
    particles.saturation[i] = s;
    wettest = std::max(wettest, s);
    particles.cohesion[i] = m.law.cohesion(s);
    particles.frictionCoefficient[i] = m.frictionCoefficient * m.law.frictionFactor(s);
    // Mud: the mixture's dynamic viscosity mu'(S) as a kinematic one, plus the sand's own.
    particles.viscosity[i] = m.kinematicViscosity + m.law.mixtureViscosity(s) / m.restDensity;
  }
  return wettest;
}

void startDarcyStep(std::size_t particleCount, PorousScratch& scratch) {
  scratch.conductanceReady.assign(particleCount, 0);
}

namespace {
// The conductance of i's neighbour slots. The same float expression from
// either side of a pair (r^2, x.grad W, the lists' dW/dr / r and the harmonic
// mean do not depend on the order), so the exchange stays antisymmetric.
void computeConductance(std::size_t i, const ParticleStore& particles, const NeighbourLists& neighbours,
                        const std::vector<MaterialParams>& materials,
                        const DarcyParams& params, std::vector<Real>& conductance) {
  const Vec3* x = particles.position.data();
  const MaterialIndex* mat = particles.material.data();
  const Real epsilon = laplacianEpsilon(params.smoothingLength);
  const MaterialParams& mi = materials[mat[i]];
  for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
    const std::uint32_t j = neighbours.index[k];
    const MaterialParams& mj = materials[mat[j]];
    if (!mi.isSand || !mj.isSand || j == i) {
      conductance[k] = 0;
      continue;
    }
    const Vec3 xij = x[i] - x[j];
    const Real r2 = xij.squaredNorm();
    const Real permeability = 2 * mi.permeability * mj.permeability / (mi.permeability + mj.permeability);
    conductance[k] = params.waterDensity * permeability / params.waterViscosity * params.bulkVolume *
                     laplacianPairWeight(params.bulkVolume, xij, neighbours.kernelDerivative[k] * xij, r2, epsilon);
  }
}
}  // namespace

double diffuseStoredWater(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                          const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                          const std::vector<MaterialParams>& materials, const DarcyParams& params, Real dt,
                          PorousScratch& scratch) {
  const std::size_t n = particles.size();
  scratch.potential.resize(n);
  scratch.limiter.resize(n);
  scratch.change.resize(n);
  scratch.unlimitedNet.resize(n);
  scratch.active.resize(n);
  scratch.drainFlux.assign(n, 0);
  scratch.drained.assign(n, 0);
  scratch.conductance.resize(neighbours.index.size());
  if (scratch.conductanceReady.size() != n) scratch.conductanceReady.assign(n, 0);
  const Vec3* x = particles.position.data();
  const MaterialIndex* mat = particles.material.data();
  const Real epsilon = laplacianEpsilon(params.smoothingLength);
  neighbours.requireKernels("diffuseStoredWater", n);
  // Hydraulic potential (docs/model.md): p(S) = k_p S + k_o max(0, S - 1), the pore
  // pressure where it is solved (0 elsewhere), gravity folded in.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialParams& m = materials[mat[i]];
    const Real s = particles.saturation[i];
    scratch.potential[i] = m.isSand ? m.capillaryPressure * s + m.oversaturationPressure * std::max(Real(0), s - 1) +
                                          particles.porePressure[i] - params.waterDensity * params.gravity.dot(x[i])
                                    : 0;
  }
  // Q_ij, the same expression from either side with the sign flipped.
  auto pairFlux = [&](std::size_t i, std::uint32_t j, std::uint32_t slot) -> Real {
    // Dry pairs exchange nothing (k_r = S upwind): most of a dry pile, skipped cheaply.
    if (particles.saturation[i] <= kDrySaturation && particles.saturation[j] <= kDrySaturation) return 0;
    const Real dPhi = scratch.potential[i] - scratch.potential[j];
    const Real donorSaturation = dPhi > 0 ? particles.saturation[i] : particles.saturation[j];
    const Real relative = std::min(Real(1), std::max(Real(0), donorSaturation));
    return scratch.conductance[slot] * relative * dPhi;
  };
  // Pass 1: every pair flux of i's list and the positivity limiter of each
  // donor from its total outflow. Pass 2 recomputes the fluxes it needs from
  // the same inputs (the same bits), which is cheaper than writing one per
  // neighbour slot in every substep (measured on fig. 4, CHANGELOG.md).
  // Whether any donor is limited (alpha_i < 1). Where none is, every pair's
  // limited flux is its flux, and pass 2 reduces to the net that pass 1
  // summed in the same order (the same bits), so its pair loop is skipped.
  int anyLimited = 0;
  // Dynamic: only sand (or the interface) works here, and the Morton order groups it,
  // so equal index ranges would be unequal work. Each iteration writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256) reduction(| : anyLimited)
  for (std::size_t i = 0; i < n; ++i) {
    Real out = 0;
    double net = 0;
    // Fluid particles hold no stored water, and a dry sand particle with only
    // dry neighbours (most of a dry pile) has only dry pairs: neither
    // exchanges anything, and their list slots are never read.
    const bool sand = materials[mat[i]].isSand;
    bool wet = sand && particles.saturation[i] > kDrySaturation;
    for (std::uint32_t k = neighbours.begin(i); sand && !wet && k < neighbours.end(i); ++k)
      wet = particles.saturation[neighbours.index[k]] > kDrySaturation;
    scratch.active[i] = wet;
    if (!wet) {
      scratch.limiter[i] = 1;
      scratch.unlimitedNet[i] = 0;
      continue;
    }
    // Both sides of an exchanging pair are active (a wet particle makes its
    // neighbours active), so both compute their slots in the same substep.
    if (!scratch.conductanceReady[i]) {
      computeConductance(i, particles, neighbours, materials, params, scratch.conductance);
      scratch.conductanceReady[i] = 1;
    }
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      const Real q = scratch.conductance[k] != 0 ? pairFlux(i, j, k) : Real(0);
      out += std::max(Real(0), q);
      if (q != 0) net += double(q);  // pass 2's sum with every alpha = 1
    }
    scratch.unlimitedNet[i] = net;
    // Outflow into draining faces, p = 0 behind them (outflow only: a drain gives no water).
    const MaterialParams& mi = materials[mat[i]];
    Real drain = 0;
    const std::uint32_t drainEnd = boundary.anyDrain ? boundaryNeighbours.end(i) : boundaryNeighbours.begin(i);
    for (std::uint32_t k = boundaryNeighbours.begin(i); k < drainEnd; ++k) {
      const std::uint32_t b = boundaryNeighbours.index[k];
      if (!boundary.drains(b)) continue;
      const Vec3 xib = x[i] - boundary.position[b];
      const Real r2 = xib.squaredNorm();
      const Real conductance =
          params.waterDensity * mi.permeability / params.waterViscosity * params.bulkVolume *
          laplacianPairWeight(boundary.volume[b], xib, kernel.gradient(xib, std::sqrt(r2)), r2, epsilon);
      // The face is at p = 0 in full pores; the sample extrapolates through it (boundary_particles.h).
      const Real dPhi = boundary.drainFactor(b, x[i]) *
                        (scratch.potential[i] -
                         (mi.capillaryPressure - params.waterDensity * params.gravity.dot(boundary.drainPoint[b])));
      const Real relative = std::min(Real(1), std::max(Real(0), particles.saturation[i]));
      drain += std::max(Real(0), conductance * relative * dPhi);
    }
    scratch.drainFlux[i] = drain;
    out += drain;
    const double available = particles.storedWater[i];
    scratch.limiter[i] = double(out) * dt > available ? Real(available / (double(out) * dt)) : Real(1);
    anyLimited |= scratch.limiter[i] < 1 ? 1 : 0;
  }
  // Pass 2: the limited, antisymmetric exchange (gather).
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    double net = 0;
    if (!scratch.active[i]) {
      scratch.change[i] = 0;
      continue;
    }
    if (anyLimited) {
      for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
        const std::uint32_t j = neighbours.index[k];
        const Real q = scratch.conductance[k] != 0 ? pairFlux(i, j, k) : Real(0);
        if (q != 0) net += double(q > 0 ? scratch.limiter[i] * q : scratch.limiter[j] * q);
      }
    } else {
      net = scratch.unlimitedNet[i];
    }
    scratch.drained[i] = double(dt) * double(scratch.limiter[i] * scratch.drainFlux[i]);
    scratch.change[i] = -double(dt) * net - scratch.drained[i];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!materials[mat[i]].isSand) continue;
    const double stored = std::max(0.0, particles.storedWater[i] + scratch.change[i]);
    particles.mass[i] += Real(stored - particles.storedWater[i]);  // the particle's mass includes its water
    particles.storedWater[i] = stored;
  }
  return orderedSum(n, scratch.partial, [&](std::size_t i) { return scratch.drained[i]; });
}

Real porousTimeStepLimit(const std::vector<MaterialParams>& materials, const DarcyParams& params,
                         Real maxSaturation) {
  Real limit = std::numeric_limits<Real>::infinity();
  // The flux's largest response to a donor's own saturation: d/dS_i [k_r(S_i) Phi(S_i)] with k_r = min(1, S),
  // at most 2 S k_p below full pores (a front into dry sand, S_j = 0), k_p + k_o above them.
  const Real relative = std::min(Real(1), Real(2) * std::max(Real(0), maxSaturation));
  for (const auto& m : materials) {
    if (!m.isSand) continue;
    const Real stiffness =
        relative * m.capillaryPressure + (maxSaturation > Real(1) ? m.oversaturationPressure : Real(0));
    if (stiffness <= 0) continue;
    const Real diffusivity = m.permeability * stiffness / (params.waterViscosity * m.porosity);
    limit = std::min(limit, Real(0.5) * params.smoothingLength * params.smoothingLength / (3 * diffusivity));
  }
  return limit;
}

}  // namespace silt

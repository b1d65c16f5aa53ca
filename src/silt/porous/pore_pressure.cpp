#include "silt/porous/pore_pressure.h"

#include <algorithm>
#include <cmath>

#include "silt/core/laplacian_weight.h"
#include "silt/core/ordered_sum.h"

namespace silt {

void solvePorePressure(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                       const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                       const std::vector<MaterialParams>& materials, const PorePressureParams& params,
                       const PorePressureSettings& settings, PorePressureScratch& scratch,
                       PorePressureReport& report) {
  const std::size_t n = particles.size();
  report = {};
  scratch.unknown.resize(n);
  scratch.headFromWater.resize(n);
  scratch.waterPressure.resize(n);
  scratch.diagonal.resize(n);
  scratch.rightSide.resize(n);
  scratch.solution.resize(n);
  scratch.product.resize(n);
  scratch.pairWeight.resize(neighbours.index.size());
  const Vec3* x = particles.position.data();
  const MaterialIndex* mat = particles.material.data();
  const Real* saturation = particles.saturation.data();
  Real* porePressure = particles.porePressure.data();
  const Real volume = params.bulkVolume;
  const Real epsilon = laplacianEpsilon(params.smoothingLength);

  // One pass over each saturated particle's pairs: the pair weights of (2),
  // the diagonal and the gravity source, and whether the particle is an
  // unknown (its kernel filled by sand, water or walls) or a free-surface
  // particle, whose p_w is known. Water and unsaturated sand are known too.
  const Real rhoW = params.waterDensity;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    char inside = 0;
    bool headFromWater = false;
    Real surfacePressure = 0;
    scratch.diagonal[i] = 1;  // known particles: the identity, so that the preconditioner is defined
    scratch.rightSide[i] = 0;
    const MaterialParams& mi = materials[mat[i]];
    if (mi.isSand && saturation[i] >= kSaturatedPores) {
      Real fill = 0, sandFill = 0;  // of everything, and of sand and walls
      Vec3 outward = Vec3::Zero();  // -sum V grad W: towards where the kernel is empty
      bool touchesWater = false;
      double diagonal = 0, gravitySource = 0;
      for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
        const std::uint32_t j = neighbours.index[k];
        const MaterialParams& mj = materials[mat[j]];
        const Vec3 xij = x[i] - x[j];
        const Real r2 = xij.squaredNorm(), r = std::sqrt(r2);
        const Vec3 gradW = kernel.gradient(xij, r);
        fill += volume * kernel.value(r);
        if (mj.isSand) sandFill += volume * kernel.value(r);
        outward -= volume * gradW;
        touchesWater = touchesWater || !mj.isSand;
        if (j == i) {
          scratch.pairWeight[k] = 0;
          continue;
        }
        const Real permeability =
            mj.isSand ? 2 * mi.permeability * mj.permeability / (mi.permeability + mj.permeability) : mi.permeability;
        // The same float expression from either side of an unknown pair, so the matrix is symmetric.
        const Real w = permeability * laplacianPairWeight(volume, xij, gradW, r2, epsilon);
        scratch.pairWeight[k] = w;
        diagonal += w;
        gravitySource += double(w) * double(rhoW * params.gravity.dot(xij));
      }
      for (std::uint32_t k = boundaryNeighbours.begin(i); k < boundaryNeighbours.end(i); ++k) {
        const std::uint32_t b = boundaryNeighbours.index[k];
        const Vec3 xib = x[i] - boundary.position[b];
        const Real r = xib.norm();
        const Vec3 gradW = kernel.gradient(xib, r);
        fill += boundary.volume[b] * kernel.value(r);
        sandFill += boundary.volume[b] * kernel.value(r);
        outward -= boundary.volume[b] * gradW;
        if (boundary.drains(b)) {
          // A draining face holds p_w = 0 (the air behind its filter), and its
          // sample the head of that face: a known neighbour of (2), with the
          // sand's own permeability.
          // The pair term w (H_i - H_b) = w beta (H_i - H_face), H = p - rho_w g . x
          // the head and H_face = -rho_w g . x_face (boundary_particles.h).
          const Real w = mi.permeability * laplacianPairWeight(boundary.volume[b], xib, gradW, r * r, epsilon) *
                         boundary.drainFactor(b, x[i]);
          diagonal += w;
          gravitySource += double(w) * double(rhoW * params.gravity.dot(x[i] - boundary.drainPoint[b]));
        }
      }
      // Pores open to free water take its pressure through the solve, even
      // across the gap that SPH leaves between two phases.
      // The sand's own surface under free water takes the water's head (set
      // below, once the heads are known): the pond reaches its pores, across
      // the gap of about 0.4 dx that SPH leaves between the phases, which as
      // a pair weight read as a resistance (a permeameter's bed lost 8 % of its
      // head at its top, docs/model.md "Effective stress").
      headFromWater = touchesWater && sandFill < kFreeSurfaceFill;
      inside = !headFromWater && (fill >= kFreeSurfaceFill || touchesWater);
      if (inside) {
        scratch.diagonal[i] = diagonal > 0 ? diagonal : 1;
        scratch.rightSide[i] = gravitySource;
      } else {
        // A surface particle's pores are full up to its outer face, half a
        // spacing out: p_w there is 0, so at its centre the water above it
        // weighs rho_w (-g . n) dx/2 (0 on a vertical face, a seepage face).
        const Real norm = outward.norm();
        if (norm > 0)
          surfacePressure =
              std::max(Real(0), -rhoW * params.gravity.dot(outward / norm) * Real(0.5) * params.spacing);
      }
    }
    scratch.unknown[i] = inside;
    scratch.headFromWater[i] = headFromWater;
    if (!inside) porePressure[i] = surfacePressure;
  }

  // The Shepard mean over the free water around i of the head p - rho_w g . x,
  // with p read from waterPressureOf(j), returned as a pressure at x_i.
  struct WaterHead {
    Real pressure = 0;
    bool found = false, touchesSand = false;
  };
  auto shepardWaterHead = [&](std::size_t i, auto waterPressureOf) {
    WaterHead mean;
    double head = 0, weightSum = 0;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (materials[mat[j]].isSand) {
        mean.touchesSand = true;
        continue;
      }
      const double weight = kernel.value((x[i] - x[j]).norm());
      head += weight * double(waterPressureOf(j) - rhoW * params.gravity.dot(x[j]));
      weightSum += weight;
    }
    mean.found = weightSum > 0;
    if (mean.found) mean.pressure = Real(head / weightSum + double(rhoW * params.gravity.dot(x[i])));
    return mean;
  };

  // The free water's pressure as the pores see it: the head p - rho_w g . x,
  // Shepard-averaged over the water around each water particle that touches
  // sand. The layer of water on a bed alternates in pressure with the next
  // (by 5 % of the hydrostatic pressure in a resting WCSPH tank over a bed);
  // the average is the head of the water body.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.waterPressure[i] = 0;
    if (materials[mat[i]].isSand) continue;
    const WaterHead mean = shepardWaterHead(i, [&](std::uint32_t j) { return std::max(Real(0), particles.pressure[j]); });
    if (mean.touchesSand && mean.found) scratch.waterPressure[i] = mean.pressure;
  }

  // Surface sand under free water: the Shepard mean of the heads of the water
  // around it, as a pressure at its own centre.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!scratch.headFromWater[i]) continue;
    const WaterHead mean = shepardWaterHead(i, [&](std::uint32_t j) { return scratch.waterPressure[j]; });
    if (mean.found) porePressure[i] = std::max(Real(0), mean.pressure);
  }

  // The known neighbours moved to the right side of (2), from the weights
  // above, and the warm start (last step's p_w).
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.solution[i] = 0;
    if (!scratch.unknown[i]) continue;
    double known = 0;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      // Free water at its averaged head; sand at what the first pass set.
      if (!scratch.unknown[j] && j != i)
        known += double(scratch.pairWeight[k]) *
                 double(materials[mat[j]].isSand ? porePressure[j] : scratch.waterPressure[j]);
    }
    scratch.rightSide[i] += known;
    scratch.solution[i] = porePressure[i];
  }

  // A u over the unknowns (known particles' rows and columns are dropped).
  auto multiply = [&](const std::vector<double>& u, std::vector<double>& out) {
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t i = 0; i < n; ++i) {
      if (!scratch.unknown[i]) {
        out[i] = 0;
        continue;
      }
      double sum = scratch.diagonal[i] * u[i];
      for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
        const std::uint32_t j = neighbours.index[k];
        if (scratch.unknown[j]) sum -= double(scratch.pairWeight[k]) * u[j];
      }
      out[i] = sum;
    }
  };
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    return orderedSum(n, scratch.partial, [&](std::size_t i) { return a[i] * b[i]; });
  };
  report.unknowns = std::size_t(orderedSum(n, scratch.partial, [&](std::size_t i) { return double(scratch.unknown[i]); }));
  if (report.unknowns == 0) return;

  // Jacobi-preconditioned conjugate gradients (core/conjugate_gradient.h), from r = b - A u.
  multiply(scratch.solution, scratch.product);
  scratch.solver.residual.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    scratch.solver.residual[i] = scratch.unknown[i] ? scratch.rightSide[i] - scratch.product[i] : 0;
  const double rightNorm = std::sqrt(dot(scratch.rightSide, scratch.rightSide));
  const ConjugateGradientResult solved = solveConjugateGradient(
      scratch.solution, multiply, [&](std::size_t i, double r) { return r / scratch.diagonal[i]; },
      double(settings.tolerance) * rightNorm, settings.maxIterations, scratch.solver);
  report.iterations = solved.iterations;
  const double norm = solved.residualNorm;
  report.residual = rightNorm > 0 ? norm / rightNorm : 0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (scratch.unknown[i]) porePressure[i] = std::max(Real(0), Real(scratch.solution[i]));
}

}  // namespace silt

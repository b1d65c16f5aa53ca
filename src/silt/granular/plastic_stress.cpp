#include "silt/granular/plastic_stress.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "silt/core/ordered_sum.h"
#include "silt/granular/velocity_gradient.h"

namespace silt {
namespace {
Mat3 deviatoric(const Mat3& m) { return m - (m.trace() / Real(3)) * Mat3::Identity(); }

// A neighbourhood whose moment matrix has an eigenvalue under this (a
// particle with sand on one side only, at a corner or a thin edge) keeps the
// plain gradient: the inverse would amplify the noise of a few neighbours.
constexpr Real kMinMomentEigenvalue = Real(0.25);
}  // namespace

Real rootJ2(const Mat3& stress) {
  const Mat3 s = deviatoric(stress);
  return std::sqrt(Real(0.5) * s.squaredNorm());
}

Real druckerPragerYield(Real tanPhi, Real cohesion, Real pressure) {
  const Real secant = std::sqrt(1 + tanPhi * tanPhi);
  // sin(phi) = tan/sec, cos(phi) = 1/sec: the plane-strain match of Mohr-Coulomb
  // for a flow without volume change (docs/model.md).
  return (tanPhi * std::max(pressure, Real(0)) + cohesion) / secant;
}

bool projectOntoYieldSurface(Mat3& deviator, Real yield) {
  const Real size = std::sqrt(Real(0.5) * deviator.squaredNorm());
  if (size <= yield) return false;
  deviator *= (size > 0 ? yield / size : Real(0));
  return true;
}

namespace {
struct SolveView {
  std::size_t n;
  const Real* m;
  const Real* rho;
  const MaterialIndex* mat;
  const std::vector<MaterialParams>& materials;
  bool isSand(std::size_t i) const { return materials[mat[i]].isSand; }
};

SolveView viewOf(const ParticleStore& particles, const std::vector<MaterialParams>& materials) {
  return {particles.size(), particles.mass.data(), particles.density.data(), particles.material.data(), materials};
}

// (1)'s right side for particle i, from the Shepard mean of p - p_w over the
// sand around it (sums gathered by the caller's neighbour pass).
Real yieldStressOf(const ParticleStore& particles, std::size_t i, Real pressureSum, Real weightSum) {
  const Real invSqrt3 = Real(1) / std::sqrt(Real(3));
  // The saturation laws give mu = sqrt(3) tan(phi) and c in the sqrt(3) sigma_s
  // form (MaterialParams); (1) takes tan(phi) and the Mohr-Coulomb c.
  const Real meanStress =
      weightSum > 0 ? pressureSum / weightSum : particles.pressure[i] - particles.porePressure[i];
  return druckerPragerYield(particles.frictionCoefficient[i] * invSqrt3, particles.cohesion[i] * invSqrt3,
                            meanStress);
}

// (2): the velocities the stress terms give, out_i = base_i + (dt/rho_i) sum_j V_j
// (s_i L_i + s_j L_j) grad W_ij: the force whose work is the stress power
// sum_i V_i s_i : D_i of the corrected D (antisymmetric per pair, so it
// conserves momentum; with L = I it is the usual symmetric form). Rows that
// are not sand get base_i. out may be base: row i reads only its own base_i.
// The pairs are the step's sand pairs (i's own slot adds a zero).
void stressVelocities(const SolveView& view, const SandPairCache& pairs, const std::vector<Mat3>& stressTerm, Real dt,
                      const Vec3* base, Vec3* out) {
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < view.n; ++i) {
    if (!view.isSand(i)) {
      out[i] = base[i];
      continue;
    }
    Vec3 change = Vec3::Zero();
    const Mat3& termI = stressTerm[i];
    for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
      const std::uint32_t j = pairs.index[k];
      change += pairs.volume[j] * (termI + stressTerm[j]) * pairs.gradient[k];
    }
    out[i] = base[i] + (dt / view.rho[i]) * change;
  }
}

// The plain velocity gradient over the step's sand pairs, by the same term
// as granular/velocity_gradient.h's.
Mat3 cachedVelocityGradient(const SandPairCache& pairs, std::size_t i, const Vec3* velocity) {
  Mat3 gradient = Mat3::Zero();
  for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
    const std::uint32_t j = pairs.index[k];
    addVelocityGradientTerm(gradient, pairs.volume[j], velocity[j] - velocity[i], pairs.gradient[k]);
  }
  return gradient;
}

// Counts each sand particle's sand neighbours (itself included) into
// pairs.offset and sizes the slots; the volumes too.
void sizeSandPairs(const SolveView& view, const NeighbourLists& neighbours, SandPairCache& pairs) {
  const std::size_t n = view.n;
  pairs.offset.assign(n + 1, 0);
  pairs.volume.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    pairs.volume[i] = view.m[i] / view.rho[i];
    if (!view.isSand(i)) continue;
    std::uint32_t count = 0;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) count += view.isSand(neighbours.index[k]);
    pairs.offset[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) pairs.offset[i + 1] += pairs.offset[i];
  pairs.index.resize(pairs.offset[n]);
  pairs.gradient.resize(pairs.offset[n]);
  pairs.kernel.resize(pairs.offset[n]);
}
}  // namespace

void beginPlasticStress(ParticleStore& particles, const NeighbourLists& neighbours,
                        const std::vector<MaterialParams>& materials, const PlasticStressSettings& settings, Real dt,
                        PlasticStressScratch& scratch, PlasticStressReport& report) {
  const std::size_t n = particles.size();
  scratch.gradientCorrection.resize(n);
  scratch.jacobiScale.resize(n);
  scratch.yieldStress.resize(n);
  scratch.stressTerm.resize(n);
  scratch.previousStress.resize(n);
  scratch.extrapolated.resize(n);
  scratch.velocity.resize(n);
  scratch.atYield.resize(n);
  scratch.residual.resize(n);
  scratch.momentumAge = 0;
  scratch.lastResidual = std::numeric_limits<Real>::infinity();
  report = {};
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Real* m = particles.mass.data();
  const Real* rho = particles.density.data();
  const MaterialIndex* mat = particles.material.data();
  Mat3* stress = particles.granularStress.data();
  auto isSand = [&](std::size_t i) { return materials[mat[i]].isSand; };
  neighbours.requireKernels("beginPlasticStress", particles.size());
  SandPairCache& pairs = scratch.pairs;
  sizeSandPairs(viewOf(particles, materials), neighbours, pairs);

  // Setup: correction, Jacobi diagonal, yield stress, and the stress carried
  // over, rotated with the sand and brought back within the yield surface.
  // Dynamic: the sand is a contiguous part of the Morton order. Each iteration
  // writes only its own particle.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.velocity[i] = v[i];
    scratch.atYield[i] = 0;
    if (!isSand(i)) {
      scratch.jacobiScale[i] = 0;
      scratch.stressTerm[i].setZero();
      scratch.extrapolated[i].setZero();
      scratch.previousStress[i].setZero();
      stress[i].setZero();
      continue;
    }
    Mat3 moment = Mat3::Zero(), stiffness = Mat3::Zero();
    Real pressureSum = 0, weightSum = 0;
    std::uint32_t slot = pairs.offset[i];
    const Mat3 rawGradient = sandVelocityGradient(
        i, v, x, m, rho, neighbours, isSand,
        [&](std::uint32_t j, const Vec3& xij, Real w, Real volume, const Vec3& gradW) {
          pairs.index[slot] = j;
          pairs.gradient[slot] = gradW;
          pairs.kernel[slot] = w;
          ++slot;
          const Real weight = volume * w;
          pressureSum += weight * (particles.pressure[j] - particles.porePressure[j]);  // Terzaghi: p' = p - p_w
          weightSum += weight;
          moment -= volume * xij * gradW.transpose();  // sum V_j (x_j - x_i) grad W^T, ~ I inside the sand
          stiffness += volume * gradW * gradW.transpose();
        });
    Mat3 correction = Mat3::Identity();
    const Eigen::SelfAdjointEigenSolver<Mat3> eigen(Real(0.5) * (moment + moment.transpose()),
                                                     Eigen::EigenvaluesOnly);
    if (eigen.eigenvalues().minCoeff() >= kMinMomentEigenvalue) correction = moment.inverse();
    scratch.gradientCorrection[i] = correction;
    // d(dev D_i)/d(s_i) through the neighbours' velocities in (2): -(dt/rho_i) kappa_i,
    // with the corrected gradients L_i grad W_ij: sum_j V_j (L g)(L g)^T = L K L^T.
    const Real kappa = (m[i] / rho[i]) * (correction * stiffness * correction.transpose()).trace() / Real(3);
    scratch.jacobiScale[i] = kappa > 0 ? settings.relaxation * rho[i] / (dt * kappa) : Real(0);
    scratch.yieldStress[i] = yieldStressOf(particles, i, pressureSum, weightSum);
    const Mat3 velocityGradient = rawGradient * correction;
    const Mat3 spin = Real(0.5) * (velocityGradient - velocityGradient.transpose());
    Mat3 s = deviatoric(stress[i] + dt * (spin * stress[i] - stress[i] * spin));  // Jaumann rotation
    projectOntoYieldSurface(s, scratch.yieldStress[i]);
    stress[i] = s;
    scratch.extrapolated[i] = s;
    scratch.stressTerm[i] = s * correction;
  }
}

void plasticStressVelocities(const ParticleStore& particles, const std::vector<MaterialParams>& materials, Real dt,
                             PlasticStressScratch& scratch) {
  stressVelocities(viewOf(particles, materials), scratch.pairs, scratch.stressTerm, dt, particles.velocity.data(),
                   scratch.velocity.data());
}

bool plasticStressUpdate(ParticleStore& particles, const std::vector<MaterialParams>& materials,
                         const PlasticStressSettings& settings, bool updateYield, PlasticStressScratch& scratch,
                         PlasticStressReport& report) {
  const SolveView view = viewOf(particles, materials);
  const std::size_t n = view.n;
  const SandPairCache& pairs = scratch.pairs;
  Mat3* stress = particles.granularStress.data();
  auto isSand = [&](std::size_t i) { return view.isSand(i); };
  // (3) at y_k. The residual is the shear rate that y_k leaves in the sand
  // that stays inside the surface (sand on the surface may flow).
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.residual[i] = 0;
    if (!isSand(i) || scratch.jacobiScale[i] == 0) continue;
    const Mat3 rawGradient = cachedVelocityGradient(pairs, i, scratch.velocity.data());
    if (updateYield) {
      Real pressureSum = 0, weightSum = 0;
      for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
        const std::uint32_t j = pairs.index[k];
        const Real weight = pairs.volume[j] * pairs.kernel[k];
        pressureSum += weight * (particles.pressure[j] - particles.porePressure[j]);
        weightSum += weight;
      }
      scratch.yieldStress[i] = yieldStressOf(particles, i, pressureSum, weightSum);
    }
    const Mat3 velocityGradient = rawGradient * scratch.gradientCorrection[i];
    const Mat3 shearRate = deviatoric(Real(0.5) * (velocityGradient + velocityGradient.transpose()));
    Mat3 s = scratch.extrapolated[i] + scratch.jacobiScale[i] * shearRate;
    scratch.atYield[i] = projectOntoYieldSurface(s, scratch.yieldStress[i]);
    if (!scratch.atYield[i]) scratch.residual[i] = std::sqrt(Real(0.5) * shearRate.squaredNorm());
    scratch.previousStress[i] = stress[i];
    stress[i] = s;
  }
  report.iterations += 1;
  std::vector<double>& partial = scratch.partialSums;
  const double staticCount = orderedSum(n, partial, [&](std::size_t i) {
    return isSand(i) && scratch.jacobiScale[i] != 0 && !scratch.atYield[i] ? 1.0 : 0.0;
  });
  const double residualSum = orderedSum(n, partial, [&](std::size_t i) { return scratch.residual[i]; });
  report.residual = Real(staticCount > 0 ? residualSum / staticCount : 0.0);
  const bool converged = report.residual <= settings.tolerance;
  // With settings.accelerate, Nesterov's acceleration of the projected iteration (Mazhar et al. 2015,
  // APGD): the strain rate is evaluated at y_k = s_k + theta_k (s_k - s_k-1),
  // theta_k = k / (k + 3), restarted at 0 whenever the residual grows.
  // extrapolated holds y_k and stressTerm y_k L at the top of each iteration (y_0 = s_0).
  scratch.momentumAge = report.residual > scratch.lastResidual ? 0 : scratch.momentumAge + 1;
  scratch.lastResidual = report.residual;
  const Real theta = settings.accelerate ? Real(scratch.momentumAge) / Real(scratch.momentumAge + 3) : Real(0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.extrapolated[i] = stress[i] + theta * (stress[i] - scratch.previousStress[i]);
    scratch.stressTerm[i] = scratch.extrapolated[i] * scratch.gradientCorrection[i];
  }
  return converged;
}

void finishPlasticStress(ParticleStore& particles, const std::vector<MaterialParams>& materials, Real dt,
                         PlasticStressScratch& scratch, PlasticStressReport& report) {
  const SolveView view = viewOf(particles, materials);
  const std::size_t n = view.n;
  const Mat3* stress = particles.granularStress.data();
  // The velocities of the last s_k itself (not of y_k), and the static flag.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    scratch.stressTerm[i] = stress[i] * scratch.gradientCorrection[i];
    particles.rigid[i] = view.isSand(i) && !scratch.atYield[i] ? 1 : 0;
  }
  stressVelocities(view, scratch.pairs, scratch.stressTerm, dt, particles.velocity.data(), particles.velocity.data());
  const double yielding =
      orderedSum(n, scratch.partialSums, [&](std::size_t i) { return scratch.atYield[i] ? 1.0 : 0.0; });
  report.yielding = std::size_t(yielding);
}

void solvePlasticStress(ParticleStore& particles, const NeighbourLists& neighbours,
                        const std::vector<MaterialParams>& materials, const PlasticStressSettings& settings, Real dt,
                        PlasticStressScratch& scratch, PlasticStressReport& report) {
  beginPlasticStress(particles, neighbours, materials, settings, dt, scratch, report);
  for (int iteration = 0; iteration < settings.maxIterations; ++iteration) {
    plasticStressVelocities(particles, materials, dt, scratch);
    if (plasticStressUpdate(particles, materials, settings, false, scratch, report)) break;
  }
  finishPlasticStress(particles, materials, dt, scratch, report);
}

}  // namespace silt

#include "silt/fluid/implicit_viscosity.h"

#include <cmath>
#include <limits>

#include "silt/core/conjugate_gradient.h"
#include "silt/core/laplacian_weight.h"
#include "silt/core/ordered_sum.h"

namespace silt {

Real ImplicitViscositySolver::timeStepLimit(Real, Real) const { return std::numeric_limits<Real>::infinity(); }

void ImplicitViscositySolver::multiply(const ParticleStore& ps, const NeighbourLists& neighbours,
                                       const std::vector<Vec3>& u, std::vector<Vec3>& out) const {
  const std::size_t n = ps.size();
  const Vec3* x = ps.position.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t* j = neighbours.index.data();
    const Vec3 ui = u[i], xi = x[i];
    out[i] = ps.mass[i] * ui - fourWaySum(neighbours.begin(i), neighbours.end(i), Vec3::Zero().eval(),
                                          [&](std::uint32_t k) {
                                            return (pairTerm_[k] * (ui - u[j[k]]).dot(xi - x[j[k]])).eval();
                                          });
  }
}

void ImplicitViscositySolver::apply(ParticleStore& ps, const NeighbourLists& neighbours,
                                    const CubicSplineKernel& kernel, const std::vector<MaterialParams>& materials,
                                    Real smoothingLength, Real dt, ViscositySolveReport& report) {
  const std::size_t n = ps.size();
  report = {};
  pairTerm_.resize(neighbours.index.size());
  inverseDiagonal_.resize(n);
  solution_.resize(n);
  product_.resize(n);
  solver_.residual.resize(n);
  const Vec3* x = ps.position.data();
  const Real* m = ps.mass.data();
  const Real* rho = ps.density.data();
  const Real* nu = ps.viscosity.data();
  const MaterialIndex* mat = ps.material.data();
  const Real epsilon = laplacianEpsilon(smoothingLength);

  // The pair terms, the diagonal blocks, the start x_0 = v* and r_0 = b - A x_0.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Mat3 diagonal = m[i] * Mat3::Identity();
    const Vec3 start = ps.velocity[i] + dt * ps.acceleration[i];
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (j == i) {
        pairTerm_[k] = Vec3::Zero();
        continue;
      }
      const Vec3 xij = x[i] - x[j];
      const Real r2 = xij.squaredNorm();
      const Real pairDensity = Real(0.5) * (rho[i] + rho[j]);
      const Real coefficient =
          dt * kViscosityFactor *
          pairViscosity(nu[i], materials[mat[i]].isSand, nu[j], materials[mat[j]].isSand) * m[i] * m[j] /
          (pairDensity * (r2 + epsilon));
      pairTerm_[k] = coefficient * kernel.gradient(xij, std::sqrt(r2));
      diagonal -= pairTerm_[k] * xij.transpose();
    }
    inverseDiagonal_[i] = diagonal.inverse();
    solution_[i] = start;
  }
  multiply(ps, neighbours, solution_, product_);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) solver_.residual[i] = m[i] * solution_[i] - product_[i];  // b - A x_0, b = m v*
  const double initialNorm = std::sqrt(orderedSum(
      n, solver_.partial, [&](std::size_t i) { return double(solver_.residual[i].squaredNorm()); }));
  const ConjugateGradientResult solved = solveConjugateGradient(
      solution_, [&](const std::vector<Vec3>& u, std::vector<Vec3>& out) { multiply(ps, neighbours, u, out); },
      [&](std::size_t i, const Vec3& r) -> Vec3 { return inverseDiagonal_[i] * r; },
      double(settings_.tolerance) * initialNorm, settings_.maxIterations, solver_);
  report.iterations = solved.iterations;
  report.residual = initialNorm > 0 ? solved.residualNorm / initialNorm : 0;
  // The viscous velocity as an acceleration: a = (v_new - v) / dt.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) ps.acceleration[i] = (solution_[i] - ps.velocity[i]) / dt;
}

}  // namespace silt

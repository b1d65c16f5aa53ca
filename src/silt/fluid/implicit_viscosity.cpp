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
                                            const Vec3 xij = xi - x[j[k]];
                                            return ((pairScale_[k] * (ui - u[j[k]]).dot(xij)) * xij).eval();
                                          });
  }
}

// The kernel parameter is unused: the lists carry dW/dr / r per slot.
void ImplicitViscositySolver::apply(ParticleStore& ps, const NeighbourLists& neighbours, const CubicSplineKernel&,
                                    const std::vector<MaterialParams>& materials, Real smoothingLength, Real dt,
                                    ViscositySolveReport& report) {
  const std::size_t n = ps.size();
  report = {};
  pairScale_.resize(neighbours.index.size());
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
  neighbours.requireKernels("ImplicitViscositySolver::apply", n);

  // The pair terms, the diagonal blocks, the start x_0 = v* and r_0 = b - A x_0.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    // The diagonal block m_i I - sum_j c_ij x_ij x_ij^T is symmetric: its six entries.
    Real xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
    const Vec3 start = ps.velocity[i] + dt * ps.acceleration[i];
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (j == i) {
        pairScale_[k] = 0;
        continue;
      }
      const Vec3 xij = x[i] - x[j];
      const Real r2 = xij.squaredNorm();
      const Real pairDensity = Real(0.5) * (rho[i] + rho[j]);
      const Real coefficient =
          dt * kViscosityFactor *
          pairViscosity(nu[i], materials[mat[i]].isSand, nu[j], materials[mat[j]].isSand) * m[i] * m[j] /
          (pairDensity * (r2 + epsilon));
      const Real c = coefficient * neighbours.kernelDerivative[k];  // the lists' dW/dr / r at these positions
      pairScale_[k] = c;
      const Vec3 cx = c * xij;
      xx += cx[0] * xij[0];
      yy += cx[1] * xij[1];
      zz += cx[2] * xij[2];
      xy += cx[0] * xij[1];
      xz += cx[0] * xij[2];
      yz += cx[1] * xij[2];
    }
    Mat3 diagonal;
    diagonal << m[i] - xx, -xy, -xz, -xy, m[i] - yy, -yz, -xz, -yz, m[i] - zz;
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

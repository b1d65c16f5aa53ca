// The shared conjugate-gradient iteration (core/conjugate_gradient.h) on
// systems whose solution is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "silt/core/conjugate_gradient.h"

namespace silt {
namespace {

// The 1D Poisson matrix tridiag(-1, 2 + shift_i, -1) with Dirichlet ends, SPD.
// A system of size n is solved exactly in at most n iterations; with
// b = A x_exact the answer is x_exact.
TEST(ConjugateGradient, SolvesAScalarPoissonSystemToItsTolerance) {
  const std::size_t n = 64;
  std::vector<double> shift(n), exact(n), b(n), x(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    shift[i] = 0.1 * double(i % 7);  // a diagonal that varies, so the Jacobi preconditioner matters
    exact[i] = std::sin(0.3 * double(i)) + 0.01 * double(i);
  }
  auto multiply = [&](const std::vector<double>& u, std::vector<double>& out) {
    for (std::size_t i = 0; i < n; ++i)
      out[i] = (2 + shift[i]) * u[i] - (i > 0 ? u[i - 1] : 0) - (i + 1 < n ? u[i + 1] : 0);
  };
  multiply(exact, b);
  ConjugateGradientScratch<double> scratch;
  scratch.residual = b;  // x_0 = 0
  double bNorm = 0;
  for (double v : b) bNorm += v * v;
  bNorm = std::sqrt(bNorm);
  const ConjugateGradientResult result = solveConjugateGradient(
      x, multiply, [&](std::size_t i, double r) { return r / (2 + shift[i]); }, 1e-12 * bNorm, 200, scratch);
  EXPECT_LE(result.residualNorm, 1e-12 * bNorm);
  EXPECT_LE(result.iterations, int(n));
  EXPECT_GT(result.iterations, 1);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], exact[i], 1e-9) << i;
  // The reported residual is the true one.
  std::vector<double> ax(n);
  multiply(x, ax);
  double trueNorm = 0;
  for (std::size_t i = 0; i < n; ++i) trueNorm += (b[i] - ax[i]) * (b[i] - ax[i]);
  EXPECT_NEAR(std::sqrt(trueNorm), result.residualNorm, 1e-10 * bNorm);
}

// A block system over Vec3 values (each component coupled to its neighbours'
// by a chain, plus a 3x3 SPD block on the diagonal), preconditioned by the
// inverse block, and a cap on the iterations that is honoured.
TEST(ConjugateGradient, SolvesABlockSystemAndStopsAtItsCap) {
  const std::size_t n = 40;
  Mat3 block;
  block << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 5;
  const Mat3 inverse = block.inverse();
  std::vector<Vec3> exact(n), b(n), x(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) exact[i] = Vec3(Real(std::cos(0.2 * double(i))), Real(i % 3), Real(-0.5));
  auto multiply = [&](const std::vector<Vec3>& u, std::vector<Vec3>& out) {
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 sum = block * u[i];
      if (i > 0) sum -= u[i - 1];
      if (i + 1 < n) sum -= u[i + 1];
      out[i] = sum;
    }
  };
  multiply(exact, b);
  auto precondition = [&](std::size_t, const Vec3& r) -> Vec3 { return inverse * r; };
  ConjugateGradientScratch<Vec3> scratch;
  scratch.residual = b;
  std::vector<Vec3> capped = x;
  const ConjugateGradientResult early = solveConjugateGradient(capped, multiply, precondition, 0.0, 3, scratch);
  EXPECT_EQ(early.iterations, 3);
  EXPECT_GT(early.residualNorm, 0);
  scratch = {};
  scratch.residual = b;
  const ConjugateGradientResult result = solveConjugateGradient(x, multiply, precondition, 1e-5, 500, scratch);
  EXPECT_LT(result.residualNorm, 1e-5);
  EXPECT_LT(result.residualNorm, early.residualNorm);
  for (std::size_t i = 0; i < n; ++i) EXPECT_LT((x[i] - exact[i]).norm(), 1e-4) << i;
}

}  // namespace
}  // namespace silt

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "silt/core/kernel.h"

using namespace silt;

// The kernel integrates to 1 over its support (midpoint rule on a fine grid).
TEST(CubicSplineKernel, IntegratesToOne) {
  const CubicSplineKernel kernel(Real(0.02));
  const int n = 80;
  const double step = 2.0 * 0.02 / n;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double x = -0.02 + (i + 0.5) * step, y = -0.02 + (j + 0.5) * step, z = -0.02 + (k + 0.5) * step;
        sum += kernel.value(Real(std::sqrt(x * x + y * y + z * z))) * step * step * step;
      }
  EXPECT_NEAR(sum, 1.0, 1e-3);
}

TEST(CubicSplineKernel, CompactSupportAndContinuity) {
  const CubicSplineKernel kernel(Real(1));
  EXPECT_EQ(kernel.value(Real(1)), Real(0));
  EXPECT_EQ(kernel.value(Real(1.5)), Real(0));
  EXPECT_EQ(kernel.derivativeOverR(Real(1.01)), Real(0));
  // The two branches meet at q = 1/2: W = 2k (1/2)^3 = k/4.
  EXPECT_NEAR(kernel.value(Real(0.5) - Real(1e-6)), kernel.value(Real(0.5) + Real(1e-6)), 1e-5);
  EXPECT_NEAR(kernel.value(Real(0.5)), kernel.valueAtZero() / 4, 1e-6);
}

TEST(CubicSplineKernel, GradientIsAntisymmetricAndMatchesFiniteDifference) {
  const CubicSplineKernel kernel(Real(0.02));
  const Vec3 xij(Real(0.004), Real(-0.007), Real(0.003));
  const Real r = xij.norm();
  const Vec3 g = kernel.gradient(xij, r), gji = kernel.gradient(-xij, r);
  EXPECT_NEAR((g + gji).norm(), 0.0, 1e-9 * g.norm());
  // grad W points from i towards j: x_ij . grad_i W_ij < 0.
  EXPECT_LT(xij.dot(g), 0);
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d plus = xij.cast<double>(), minus = xij.cast<double>();
    plus[a] += h;
    minus[a] -= h;
    const CubicSplineKernel k64(Real(0.02));
    const double fd = (double(k64.value(Real(plus.norm()))) - double(k64.value(Real(minus.norm())))) / (2 * h);
    EXPECT_NEAR(g[a], fd, 2e-2 * g.norm());
  }
}

// valueAndDerivativeOverR, which the neighbour search's vectorised kernel
// pass calls, repeats value() and derivativeOverR() term by term so that the
// lists carry the same bits as the scalar functions give: equal bit for bit
// over the support and past it, at 0 and at a coincident pair's 1e-10 m.
TEST(CubicSplineKernel, ValueAndDerivativeTogetherAreTheScalarFunctions) {
  const CubicSplineKernel kernel(Real(0.04));
  std::vector<Real> radii = {Real(0), Real(1e-10), Real(1e-9), Real(0.02), Real(0.04)};
  for (int k = 0; k <= 20000; ++k) radii.push_back(Real(0.044) * Real(k) / Real(20000));
  for (const Real r : radii) {
    Real value = -1, derivative = -1;
    kernel.valueAndDerivativeOverR(r, value, derivative);
    EXPECT_EQ(value, kernel.value(r)) << "r = " << r;
    EXPECT_EQ(derivative, kernel.derivativeOverR(r)) << "r = " << r;
  }
}

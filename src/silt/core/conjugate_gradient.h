#pragma once
// Preconditioned conjugate gradients (Saad 2003, Algorithm 9.1) over one value
// per particle, for the symmetric positive definite systems of the implicit
// stages: the pore-pressure Poisson equation (one double per particle, Jacobi)
// and the implicit viscosity (one Vec3 per particle, 3x3 block Jacobi). The
// stage owns its matrix (the multiply) and its preconditioner; this file owns
// the iteration. Every dot product is an ordered sum, so the iteration count
// and the result are the same bits for any thread count.
#include <cmath>
#include <cstddef>
#include <vector>

#include "silt/core/ordered_sum.h"
#include "silt/core/types.h"

namespace silt {

template <class Value>
struct ConjugateGradientScratch {
  std::vector<Value> residual;        // r = b - A x
  std::vector<Value> preconditioned;  // z = M^-1 r
  std::vector<Value> direction;       // p
  std::vector<Value> product;         // A p
  std::vector<double> partial;        // ordered-sum blocks
};

struct ConjugateGradientResult {
  int iterations = 0;
  double residualNorm = 0;  // |r| at the end
};

inline double valueDot(double a, double b) { return a * b; }
inline double valueDot(const Vec3& a, const Vec3& b) { return double(a.dot(b)); }

// The scalar that scales a Value: the step lengths alpha and beta are rounded
// to it, so a float vector is updated in float.
template <class Value>
struct ValueScalar {
  using type = double;
};
template <>
struct ValueScalar<Vec3> {
  using type = Real;
};

// On entry `solution` holds the start x_0 and `scratch.residual` holds
// b - A x_0, both of size n. multiply(u, out) sets out = A u (out has size n);
// precondition(i, r_i) returns (M^-1 r)_i. Rows the caller leaves out of the
// system must keep a zero residual and a zero product. Stops when |r| <=
// stopNorm, after maxIterations, or when the curvature p.Ap is not positive
// (the exact solution, to round-off).
template <class Value, class Multiply, class Precondition>
ConjugateGradientResult solveConjugateGradient(std::vector<Value>& solution, Multiply&& multiply,
                                               Precondition&& precondition, double stopNorm, int maxIterations,
                                               ConjugateGradientScratch<Value>& scratch) {
  using Scalar = typename ValueScalar<Value>::type;
  const std::size_t n = solution.size();
  std::vector<Value>& r = scratch.residual;
  std::vector<Value>& z = scratch.preconditioned;
  std::vector<Value>& p = scratch.direction;
  std::vector<Value>& ap = scratch.product;
  z.resize(n);
  p.resize(n);
  ap.resize(n);
  auto dot = [&](const std::vector<Value>& a, const std::vector<Value>& b) {
    return orderedSum(n, scratch.partial, [&](std::size_t i) { return valueDot(a[i], b[i]); });
  };
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    z[i] = precondition(i, r[i]);
    p[i] = z[i];
  }
  ConjugateGradientResult result;
  double rz = dot(r, z);
  result.residualNorm = std::sqrt(dot(r, r));
  while (result.residualNorm > stopNorm && result.iterations < maxIterations) {
    multiply(p, ap);
    const double curvature = dot(p, ap);
    if (!(curvature > 0)) break;
    const Scalar alpha = Scalar(rz / curvature);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      solution[i] += alpha * p[i];
      r[i] -= alpha * ap[i];
      z[i] = precondition(i, r[i]);
    }
    ++result.iterations;
    result.residualNorm = std::sqrt(dot(r, r));
    const double rzNext = dot(r, z);
    const Scalar beta = Scalar(rzNext / rz);
    rz = rzNext;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  return result;
}

}  // namespace silt

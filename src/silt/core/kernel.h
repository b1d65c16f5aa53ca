#pragma once
// Cubic spline (Monaghan M4) written with the support radius h_s, q = r / h_s.
// docs/model.md [SRC: SPlisHSPlasH SPHKernels.h, CubicKernel].
#include <algorithm>
#include <cmath>

#include "silt/core/types.h"

namespace silt {

class CubicSplineKernel {
 public:
  explicit CubicSplineKernel(Real supportRadius)
      : supportRadius_(supportRadius),
        invSupport_(Real(1) / supportRadius),
        k_(Real(8.0 / (kPi * double(supportRadius) * supportRadius * supportRadius))),
        l_(Real(48.0 / (kPi * double(supportRadius) * supportRadius * supportRadius))) {}

  Real supportRadius() const { return supportRadius_; }

  // W(r); zero for r >= h_s.
  Real value(Real r) const {
    const Real q = r * invSupport_;
    if (q <= Real(0.5)) {
      const Real q2 = q * q;
      return k_ * (Real(6) * q2 * q - Real(6) * q2 + Real(1));
    }
    if (q <= Real(1)) {
      const Real a = Real(1) - q;
      return k_ * Real(2) * a * a * a;
    }
    return Real(0);
  }

  // dW/dr divided by r, so that grad W = derivativeOverR(r) * x_ij. Zero for
  // r <= 1e-9 m (the gradient is undefined at coincident points).
  Real derivativeOverR(Real r) const {
    const Real q = r * invSupport_;
    if (q > Real(1) || r <= Real(1e-9)) return Real(0);
    const Real scale = l_ / (r * supportRadius_);
    if (q <= Real(0.5)) return scale * q * (Real(3) * q - Real(2));
    const Real a = Real(1) - q;
    return -scale * a * a;
  }

  // value(r) and derivativeOverR(r) together, term by term the same
  // expressions (GCC fuses them the same way: the same bits), with both
  // pieces computed and one selected instead of a branch on r, so that the
  // neighbour search's kernel pass vectorises (docs/performance.md).
  void valueAndDerivativeOverR(Real r, Real& value, Real& derivative) const {
    const Real q = r * invSupport_;
    const Real q2 = q * q;
    const Real a = Real(1) - q;
    const Real innerValue = k_ * (Real(6) * q2 * q - Real(6) * q2 + Real(1));
    const Real outerValue = k_ * Real(2) * a * a * a;
    value = q <= Real(0.5) ? innerValue : (q <= Real(1) ? outerValue : Real(0));
    const Real scale = l_ / (std::max(r, Real(1e-9)) * supportRadius_);  // no division by 0
    const Real innerDerivative = scale * q * (Real(3) * q - Real(2));
    const Real outerDerivative = -scale * a * a;
    derivative = (q > Real(1) || r <= Real(1e-9)) ? Real(0) : (q <= Real(0.5) ? innerDerivative : outerDerivative);
  }

  // grad_i W(x_i - x_j) for xij = x_i - x_j with |xij| = r.
  Vec3 gradient(const Vec3& xij, Real r) const { return derivativeOverR(r) * xij; }

  Real valueAtZero() const { return k_; }

 private:
  Real supportRadius_;
  Real invSupport_;
  Real k_;
  Real l_;
};

}  // namespace silt

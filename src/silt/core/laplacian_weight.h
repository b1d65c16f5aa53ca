#pragma once
// The pair weight of the SPH Laplacian of a scalar field (Brookshaw 1985;
// Cleary & Monaghan 1999 eq. 8):
//   div(k grad f)_i ~ sum_j k_ij w_ij (f_j - f_i),
//   w_ij = -2 V_j (x_ij . grad W_ij) / (r^2 + 0.01 h^2)  (>= 0),
// with x_ij = x_i - x_j. The pore-pressure solve (porous/pore_pressure.cpp)
// and the Darcy flow of stored water (porous/darcy.cpp) both build on it;
// the viscosity operators (fluid/) share its epsilon.
// Written once so that the two sides of a pair, and the two users, evaluate
// the same float expression: x_ij . grad W_ij and r^2 do not change with the
// pair's order, so w_ij = w_ji bitwise and the matrix or exchange stays
// symmetric.
#include "silt/core/types.h"

namespace silt {

// 0.01 h^2: keeps 1/r^2 finite for close pairs (Monaghan 1992).
inline Real laplacianEpsilon(Real smoothingLength) { return Real(0.01) * smoothingLength * smoothingLength; }

inline Real laplacianPairWeight(Real volume, const Vec3& xij, const Vec3& gradW, Real r2, Real epsilon) {
  return -2 * volume * xij.dot(gradW) / (r2 + epsilon);
}

}  // namespace silt

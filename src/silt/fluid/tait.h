#pragma once
#include <vector>

#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

inline constexpr Real kTaitExponent = 7;  // gamma (BT07)

// Tait equation p = B((rho/rho_0)^gamma - 1), BT07 eq. 6, with the density
// clamped at rho_0 so that p >= 0 (no tensile clumping at free surfaces).
inline Real taitPressure(Real density, Real restDensity, Real stiffness) {
  const Real ratio = density > restDensity ? density / restDensity : Real(1);
  const Real r2 = ratio * ratio, r4 = r2 * r2;
  return stiffness * (r4 * r2 * ratio - Real(1));
}

// Writes particles.pressure from particles.density.
void computePressure(ParticleStore& particles, const std::vector<MaterialParams>& materials);

}  // namespace silt

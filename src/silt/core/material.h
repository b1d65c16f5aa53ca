#pragma once
#include "silt/core/types.h"

namespace silt {

// Per-material constants the stages read, indexed by a particle's material.
struct MaterialParams {
  Real restDensity;         // rho_0 (kg/m^3)
  Real kinematicViscosity;  // nu (m^2/s)
  Real taitStiffness;       // B = rho_0 c^2 / gamma (BT07), Pa
  Real particleMass;        // rho_0 dx^3, the mass of a freshly made particle
};

}  // namespace silt

#pragma once
#include "silt/core/types.h"

namespace silt {

// Per-material constants the stages read, indexed by a particle's material.
struct MaterialParams {
  Real restDensity;         // rho_0 (kg/m^3)
  Real kinematicViscosity;  // nu (m^2/s)
  Real taitStiffness;       // B = rho_0 c^2 / gamma (BT07), Pa
  Real particleMass;        // rho_0 dx^3, the mass of a freshly made particle
  bool isSand = false;
  Real frictionCoefficient = 0;  // mu_f in sqrt(3) sigma_s = mu_f p + c: sqrt(3) tan(frictionAngle)
  Real cohesion = 0;             // c in the same law: sqrt(3) x the Mohr-Coulomb shear cohesion, Pa
  Real clusterRange = 0;         // h', m: rigid particles closer than this join one cluster
};

}  // namespace silt

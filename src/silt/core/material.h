#pragma once
#include "silt/core/types.h"
#include "silt/porous/saturation_laws.h"

namespace silt {

// Per-material constants the stages read, indexed by a particle's material.
struct MaterialParams {
  Real restDensity;         // rho_0 (kg/m^3)
  Real kinematicViscosity;  // nu (m^2/s)
  Real taitStiffness;       // B = rho_0 c^2 / gamma (BT07), Pa
  Real particleMass;        // rho_0 dx^3, the mass of a freshly made particle
  bool isSand = false;
  Real frictionCoefficient = 0;  // dry mu_f in sqrt(3) sigma_s = mu_f p + c: sqrt(3) tan(frictionAngle)
  SaturationLaw law{0, 0, Real(0.4), 0};  // cohesions in the same law: sqrt(3) x Mohr-Coulomb c
  Real porosity = 0, permeability = 0, capillaryPressure = 0;  // phi, K (m^2), k_p (Pa)
  Real absorptionRate = 0;  // k_abs, 1/s
  Real clusterRange = 0;         // h', m: rigid particles closer than this join one cluster
};

}  // namespace silt

#pragma once
#include <algorithm>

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
  Real oversaturationPressure = 0;  // k_o (Pa): p(S) = k_p S + k_o max(0, S - 1)
  Real emissionThreshold = 0;       // delta_e: surface sand above S = 1 + delta_e emits water
  Real absorptionRate = 0;  // k_abs, 1/s
  Real bedFriction = 0;    // C_f of the bed-shear law (porous/drag.h)
  Real grainDiameter = 0;  // d, m: Shields' threshold of the bed-shear law
  Real clusterRange = 0;         // h', m: rigid particles closer than this join one cluster
};

// The rest density of one particle. Sand: the material's (grains only),
// scaled by the particle's mass over a fresh particle's, since wet sand
// (grains + stored water) is denser at rest (docs/model.md, dynamic
// mass). Without it a 40 % saturated column is 10 % over its rest density and
// the Tait pressure blows it apart. Water keeps its material's: a partly
// absorbed (lighter) water particle is a sub-resolution remnant, and with a
// scaled rest density it would be a bubble that the pressure shoots out.
inline Real particleRestDensity(const MaterialParams& m, Real mass) {
  return m.isSand ? m.restDensity * (mass / m.particleMass) : m.restDensity;
}

// The kinematic viscosity of a pair (docs/model.md, "Viscosity"): the mean
// of the two within one phase; across phases (free water and sand) the
// smaller, so that mud's viscosity acts among the sand and free water next to
// mud keeps its own (with the pair mean it got about half the mud's, 1600
// times its own at 5 Pa s). Symmetric, so the pair forces stay antisymmetric.
inline Real pairViscosity(Real nuI, bool sandI, Real nuJ, bool sandJ) {
  return sandI == sandJ ? Real(0.5) * (nuI + nuJ) : std::min(nuI, nuJ);
}

// rho / rho_0 - 1 for one particle: the density error the stats report and
// simulation.maxDensityError bounds.
inline Real compression(Real density, const MaterialParams& m, Real mass) {
  return density / particleRestDensity(m, mass) - 1;
}

}  // namespace silt

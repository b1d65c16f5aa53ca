#pragma once
// Sand as a fluid (ZB05 in SPH; LD09 sec. 2; docs/model.md): strain rate
// from the SPH velocity gradient, the rigid (static-friction) test against
// Mohr-Coulomb with cohesion, and the frictional stress of flowing sand.
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

// sigma_s = |dev(sigma)| = sqrt(1/2 dev(sigma):dev(sigma)), so that sqrt(3) sigma_s is the
// von Mises equivalent stress (docs/model.md).
Real shearStress(const Mat3& stress);

// Frictional stress of flowing sand, normalised so that sqrt(3) sigma_s equals
// mu p + c exactly (docs/model.md): sigma_f = (mu p + c) sqrt(2/3) Dbar / |Dbar|
// (tension positive, so it opposes shear; ZB05's minus sign is their convention),
// with Dbar the deviatoric strain rate; zero for |Dbar| < 1e-6 1/s. p is clamped at 0.
Mat3 frictionalStress(const Mat3& strainRate, Real pressure, Real frictionCoefficient, Real cohesion);

// LD09 eq. 5: rigid if sqrt(3) sigma_s(sigma_r) < mu sigma_m + c, with the rigid stress
// sigma_r = rho D dx^2 / dt (ZB05 in tension-positive form; docs/model.md) and sigma_m = p.
bool isRigid(const Mat3& strainRate, Real density, Real pressure, Real frictionCoefficient, Real cohesion,
             Real spacing, Real dt);

struct GranularScratch {
  std::vector<Mat3> stress;       // sigma_f of flowing sand, sigma_r of rigid sand, zero for fluid; over rho^2
  std::vector<Mat3> rigidStress;  // sigma_r / rho^2 per sand particle (sigma_r cancels D in one step)
  std::vector<Vec3> velocityChange;
};

// From the predicted velocities v*: strain rate of each sand particle (sand
// neighbours, difference form, docs/model.md), rigid test (writes
// particles.rigid), and the frictional force on flowing sand added to the
// velocity: v** = v* + dt sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) grad W_ij.
//
// Two choices beyond ZB05/LD09 (docs/model.md, "Static sand"):
// - the rigid test's mean stress is max(p_i, Shepard-interpolated p of the
//   sand around i, rho_i g dx): p_i alone is acoustic noise in a resting
//   block and zero in the top layers, so static regions broke up where they
//   were loaded and a settled pile's surface crept; g is |gravity|;
// - a rigid neighbour j enters the sum with sigma_r,j (a stress within the
//   yield surface), not zero, so flowing sand feels the static sand it rests on.
//
// buoyancy: with Terzaghi's effective stress (simulation.effectiveStress), the
// floor is the grain's weight under water where the pore-pressure solve fills
// its pores (see rigidTestMeanStress); the default leaves it at rho_i g dx.
struct GrainBuoyancy {
  Real waterDensity = 0;        // rho_w under "terzaghi", else 0
  Real saturation = Real(1e30);  // the saturation from which the pore pressure is solved
};
void applyGranularFriction(ParticleStore& particles, const NeighbourLists& neighbours,
                           const std::vector<MaterialParams>& materials, Real spacing, Real gravity, Real dt,
                           const GrainBuoyancy& buoyancy, GranularScratch& scratch);

// The rigid test's mean stress (docs/model.md, "Static sand"): the larger of
// the particle's own effective pressure, the Shepard-interpolated effective
// pressure around it, and the weight of one grain on its footprint,
// (rho - rho_b) g dx. rho_b is the water's density for a grain whose pores
// the pore-pressure solve fills, since p_w then carries the pore water's
// weight (the grain's submerged unit weight, (rho_s - rho_w)(1 - phi) g, is
// rho_sat - rho_w), and 0 otherwise.
Real rigidTestMeanStress(Real ownPressure, Real interpolatedPressure, Real density, Real buoyancyDensity,
                         Real gravity, Real spacing);

}  // namespace silt

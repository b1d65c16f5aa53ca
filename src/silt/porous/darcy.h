#pragma once
// Water moving between sand particles by Darcy flow (LAD08 as reconstructed,
// docs/model.md): pairwise, antisymmetric, positivity-limited, so
// the stored water is conserved to rounding and never negative.
#include <cmath>
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

struct PorousScratch {
  std::vector<Real> potential;   // Phi_i = k_p S_i + k_o max(0, S_i - 1) + p_w,i - rho_w g . x_i
  std::vector<Real> limiter;     // alpha_i = min(1, m_f / (dt Out_i))
  std::vector<double> change;  // double, so that the antisymmetric exchange sums to zero to rounding
  std::vector<double> unlimitedNet;  // sum_j Q_ij per particle, the net outflow where no donor is limited
  // Per neighbour-list slot of a sand pair, what only the positions set:
  // -rho_w (2 Kbar / mu_w) V_i V_j (x_ij . grad W) / (r^2 + 0.01 h^2). Computed
  // for a particle the first time it exchanges in a step, then shared by the
  // step's substeps; startDarcyStep marks them all stale.
  std::vector<Real> conductance;
  std::vector<char> conductanceReady;
  std::vector<char> active;    // 1: sand with water in it or beside it (only these exchange)
  std::vector<Real> drainFlux;  // kg/s from each sand particle into the draining faces near it
  std::vector<double> drained;  // kg drained per particle in this call, summed in order
  std::vector<double> partial;
};

struct DarcyParams {
  Real waterDensity;        // rho_w
  Real waterViscosity;      // mu_w, dynamic (Pa s)
  Vec3 gravity;
  Real bulkVolume;          // V_i = dx^3
  Real smoothingLength;
};

// The positions have moved: every pair conductance is stale.
void startDarcyStep(std::size_t particleCount, PorousScratch& scratch);

// Pair flux (kg/s, i -> j): Q_ij = -rho_w (2 Kbar k_r,up / mu_w)(Phi_i - Phi_j) V_i V_j
// (x_ij . grad W)/(r^2 + 0.01 h^2), Kbar the harmonic mean, k_r,up = min(1, S_donor).
// p_w (particles.porePressure) is 0 unless the effective stress solves it.
// A draining wall sample b (boundary.drains) takes the same flux with V_b,
// K_i and Phi_b = k_p,i - rho_w g . x_b (water at p = 0 in full pores), as
// outflow only. Updates storedWater, saturation and mass of sand particles
// over dt, and returns the kg that left through the drains (summed in a fixed
// order).
double diffuseStoredWater(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                          const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                          const std::vector<MaterialParams>& materials, const DarcyParams& params, Real dt,
                          PorousScratch& scratch);

// Saturation S = m_f / (rho_w phi V); also recomputes the per-particle
// material columns (cohesion, friction coefficient, viscosity) from S.
// Returns the largest saturation of any sand particle (0 without sand), for
// porousTimeStepLimit.
Real updateMaterialLaws(ParticleStore& particles, const std::vector<MaterialParams>& materials, Real waterDensity,
                        Real bulkVolume);

// The largest stable porous time step while no sand is wetter than
// maxSaturation: 0.5 h^2 / (3 D), D = K k / (mu_w phi), k the flux's largest
// response to the donor's own saturation, min(1, 2 S_max) k_p, plus k_o once
// a pore is over full; infinity without sand or with dry sand only.
Real porousTimeStepLimit(const std::vector<MaterialParams>& materials, const DarcyParams& params,
                         Real maxSaturation);

// How many equal substeps of a step dt keep each under the limit (at least 1).
inline int porousSubsteps(Real dt, Real limit) {
  if (!(limit < dt)) return 1;
  return int(std::ceil(double(dt) / double(limit)));
}

}  // namespace silt

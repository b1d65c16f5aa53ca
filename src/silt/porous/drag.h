#pragma once
// Drag between free water and sand (`"simulation.interphaseDrag":
// "darcyForchheimer"` or `"bedShear"`, docs/model.md "Drag between water and
// sand").
//
// darcyForchheimer:
//
// Water moving at u relative to the sand's skeleton loses momentum to it at
// the Darcy-Forchheimer rate, per unit water volume
//
//   f = -beta(|u|) u,   beta = mu_w / K + c_F rho_w phi |u| / sqrt(K)        (1)
//
// (Darcy's law -grad p = (mu/K) q, with Forchheimer's inertial term, for the
// superficial velocity q = phi u, divided by the water's share phi of the
// bulk volume), with Ergun's coefficient c_F = 1.75 / sqrt(150 phi^3)
// (Ergun 1952, in Ward's 1964 form). In SPH the pair of free water i and sand
// j exchanges
//
//   m_i dv_i/dt = -V_i V_j W_ij beta_ij (v_i - v_j) = -m_j dv_j/dt            (2)
//
// so a water particle inside sand feels (1) scaled by the sand's volume
// fraction of its neighbourhood, sum_j V_j W_ij, and momentum is conserved
// per pair. beta / rho_w is 1e4 1/s for K = 1e-10 m^2, as large as 1/dt at
// WCSPH's steps and ten times DFSPH's, so an explicit step would overshoot:
// the water's side is integrated exactly for a fixed skeleton: it relaxes
// to the sand's local velocity as exp(-gamma_i dt), gamma_i = sum_j V_j W_ij
// beta_ij / rho_i. The momentum it loses goes to its sand neighbours in the
// shares of (2), gathered by each sand particle, so the exchange is
// deterministic and conserves momentum to rounding.
//
// bedShear: water flowing over a bed feels its skin friction, the quadratic
// friction law of open-channel flow,
//
//   tau_b = rho_w C_f |u_t| u_t                                             (3)
//
// with C_f the sand's `bedFriction` and u_t the water's velocity relative to
// the bed, tangential to it. Free water and sand fill separate space, so a
// water particle i sees the bed through the gradient of the sand's volume
// fraction around it,
//
//   n_i = sum_j V_j grad W_ij (sand j),   A_i = 2 V_i |n_i|                 (4)
//
// n_i is normal to the bed, and A_i is i's share of the bed's area: over the
// water above a flat bed, sum_i V_i |n_i| is half the bed's area, since the
// smoothed fraction falls from 1/2 at the interface to 0. i feels
// F_i = -A_i tau_b, integrated exactly for a bed held fixed over the step,
// |u_t'| = |u_t| / (1 + k_i |u_t| dt), k_i = A_i rho_w C_f / m_i; the normal
// part of u is left to the pressure. The bed's velocity is the Shepard mean
// over i's sand neighbours (weights V_j W_ij), and the momentum i loses goes
// to them in those shares, gathered by each sand particle, so the exchange
// conserves momentum to rounding.
//
// Which grains move is Shields' criterion. A sand particle stands for many
// grains of diameter d (the sand's `grainDiameter`), far finer than Delta x,
// so its own friction and cohesion would hold the bed against any stress a
// flow can give (tan phi rho' g Delta x, tens of Pa, against a few Pa). The
// stress a sand particle j carries is the traction it received, over its
// face V_j^(2/3): tau_j = |dp_j| / (dt V_j^(2/3)). Where it exceeds
//
//   tau_c = theta_c (rho_g - rho_w) g d,                                    (5)
//   theta_c = 0.30 / (1 + 1.2 D*) + 0.055 (1 - exp(-0.020 D*)),
//   D* = d (g (rho_g / rho_w - 1) / nu_w^2)^(1/3)
//
// (Soulsby & Whitehouse 1997; rho_g = rho_sand / (1 - phi), the grains'
// density), the top grains roll: the particle is entrained for this step, its
// cohesion and friction set to 0, so that the granular stages let the water's
// traction carry it.
#include <cstdint>
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

// simulation.interphaseDrag.
enum class InterphaseDragLaw : std::uint8_t { none, darcyForchheimer, bedShear };

struct DragScratch {
  std::vector<Vec3> velocity;       // the velocities after the exchange
  std::vector<Real> weightSum;      // water: the sum of its sand neighbours' pair weights (0: no exchange)
  std::vector<Vec3> momentumChange;  // water: m_i (v_i' - v_i); sand: the momentum it received
  std::vector<Real> criticalStress;  // bedShear: tau_c of (5) per material (0 for water)
  std::size_t entrained = 0;         // bedShear: sand particles over Shields' threshold in the last step
};

// c_F of (1) for a bed of porosity phi.
Real ergunCoefficient(Real porosity);

// beta of (1), Pa s / m^2, for water (rho_w, mu_w dynamic) at relative speed |u| in a sand.
Real dragCoefficient(const MaterialParams& sand, Real waterDensity, Real waterViscosity, Real relativeSpeed);

// One step dt of (2) on particles.velocity, between every fluid particle and
// its sand neighbours.
void applyInterphaseDrag(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                         const std::vector<MaterialParams>& materials, Real waterDensity, Real waterViscosity, Real dt,
                         DragScratch& scratch);

// Shields' critical stress (5), Pa, of a sand's grains under water (rho_w,
// mu_w dynamic), for gravity |g|.
Real criticalBedStress(const MaterialParams& sand, Real waterDensity, Real waterViscosity, Real gravity);

// One step dt of (3) on particles.velocity, for every fluid particle near
// sand; the sand over its Shields threshold (5) loses its cohesion and
// friction for the step.
void applyBedShear(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                   const std::vector<MaterialParams>& materials, Real waterDensity, Real waterViscosity, Real gravity,
                   Real dt, DragScratch& scratch);

}  // namespace silt

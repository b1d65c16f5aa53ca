#pragma once
// Drag between free water and sand (`"simulation.interphaseDrag":
// "darcyForchheimer"`, docs/model.md "Drag between water and sand").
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
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

struct DragScratch {
  std::vector<Vec3> velocity;       // the velocities after the exchange
  std::vector<Real> weightSum;      // water: sum_j V_j W_ij beta_ij over its sand neighbours
  std::vector<Vec3> momentumChange;  // water: m_i (v_i' - v_i)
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

}  // namespace silt

#pragma once
// Water particles soaking into unsaturated sand (LAD08 as reconstructed,
// docs/model.md): requests limited by the water particle's mass and
// by the sand's pore capacity (two-pass gather), momentum carried into the
// sand, exact bookkeeping so that free + stored water is conserved.
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

struct AbsorptionScratch {
  std::vector<double> fluidLimit;   // alpha_a = min(1, m_a / sum_i R_ai)
  std::vector<double> sandLimit;    // beta_i = min(1, Cap_i / sum_a alpha_a R_ai)
  std::vector<double> exactRatio;   // (m_a - m_a,new) / requested: makes the float rounding exact
  std::vector<double> given;        // water mass a water particle gives this step
  std::vector<double> gain;
  std::vector<Vec3d> momentumGain;
  std::vector<char> interface;      // 1: has a neighbour of the other phase
};

struct AbsorptionParams {
  int waterMaterial;       // the fluid that soaks in
  Real waterDensity;
  Real bulkVolume;
  Real minimumMass;        // water particles lighter than this are deleted, their rest given to the sand
  // With the effective stress ("terzaghi"): sand whose pores carry pressure
  // (S >= kSaturatedPores) and that touches free water is refilled to S = 1
  // within the step (k_abs dt taken as 1): its pores are open to the pond and
  // at its head, as the pore-pressure solve has them, so they stay full
  // whatever the Darcy flow takes from them.
  bool refillSaturated = false;
};

// Writes the absorbed water into storedWater (and mass, velocity) of sand,
// reduces water particles' mass, and flags in `remove` the water particles
// that fell below the minimum mass (the caller removes them). Returns the
// number flagged.
std::size_t absorbWater(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                        const std::vector<MaterialParams>& materials, const AbsorptionParams& params, Real dt,
                        std::vector<char>& remove, AbsorptionScratch& scratch);

}  // namespace silt

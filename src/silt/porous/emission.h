#pragma once
// Oversaturated surface sand giving water back as water particles (LAD08 as
// reconstructed, docs/model.md): a surface sand
// particle above S = 1 + delta_e gathers the excess water (above S = 1) of
// itself and its oversaturated sand neighbours; when that reaches one full
// water particle, the particle is born just outside the surface, with the
// donors' mass-weighted velocity, so that water and momentum are conserved.
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

// A water particle to be appended at the step's end (the one point where
// particles are added and removed, so that this step's neighbour lists stay valid).
struct Spawn {
  Vec3 position, velocity;
  Real mass;
};

struct EmissionScratch {
  std::vector<double> excess;       // stored water above S = 1, kg
  std::vector<char> candidate;      // surface sand above S = 1 + delta_e
  std::vector<Vec3> outward;        // -grad c / |grad c|, the surface normal
  std::vector<Real> shareWeight;    // donor: sum of W over the candidates it gives to
  std::vector<double> available;    // candidate: the excess it can gather
  std::vector<char> fired;          // candidate that emits (or tops up a light water particle) this step
  std::vector<double> fraction;     // of each donor's offer the candidate takes
  std::vector<int> mergeTarget;     // light water particle topped up instead of a new one, or -1
  std::vector<double> taken;
  std::vector<Vec3d> momentum;
  std::vector<Spawn> spawns;
  std::vector<Real> massBefore;     // kept across steps so that the serial pass does not allocate
  std::vector<std::size_t> order;
};

struct EmissionParams {
  int waterMaterial;
  Real waterDensity;
  Real bulkVolume;   // V = dx^3
  Real spacing;      // dx
  Real waterMass;    // a full water particle, rho_w dx^3
};

struct EmissionResult {
  std::size_t spawned = 0, merged = 0;
  double mass = 0;  // water moved from the pores to free particles, kg
};

// Takes the emitted water out of storedWater (and mass) of the donors, tops
// up light water particles in place, and leaves the new particles in
// scratch.spawns for the caller to append. Deterministic: gathers in
// parallel, decides the births serially in particle order.
// leaving (empty, or one flag per particle) marks the water particles that
// absorption took whole this step: they are removed at the step's end, so
// they are neither topped up (the water would vanish with them) nor in the way.
EmissionResult emitWater(ParticleStore& particles, const NeighbourLists& neighbours,
                         const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                         const CubicSplineKernel& kernel, const std::vector<MaterialParams>& materials,
                         const EmissionParams& params, const std::vector<char>& leaving, EmissionScratch& scratch);

}  // namespace silt

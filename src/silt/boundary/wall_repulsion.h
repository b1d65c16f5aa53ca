#pragma once
// A short-range wall repulsion (a penalty in the spirit of Monaghan 1994,
// sec. 6, and Monaghan & Kajtar 2009): within r0 = dx of a wall sample a
// particle is pushed away from it by
//   a = K (1 - r/r0)^2 r_hat,   K = 0.4 c^2 / r0.
// The weakest way through a lattice wall is the centre of a square of four
// samples (r = 0.71 dx from each): there the barrier, 4 K r0 (1 - 0.71)^3 / 3
// = 0.0136 c^2, stops particles up to 0.165 c, 1.65 times the design maximum
// speed c/10. Why: the wall's pressure term vanishes for a lone splash particle,
// whose density stays under rho0 (its pressure clamps at 0), so nothing else
// keeps it from drifting through the wall. Fluid at rest sits dx from the
// samples of a box wall, where this is zero. Water only: sand against a wall
// has its Coulomb wall friction, driven by the wall's pressure term, and a
// push the friction does not see let a dry column run out 2.6 times too far
// (measured: runout 6.25 L0 against Lube's 2.4). Gathers per particle.
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

void applyWallRepulsion(ParticleStore& particles, const BoundaryParticles& boundary,
                        const NeighbourLists& boundaryNeighbours, const std::vector<MaterialParams>& materials,
                        Real spacing, Real speedOfSound);

}  // namespace silt

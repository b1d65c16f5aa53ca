#pragma once
// Damp sand sticking to walls and meshes (Clavet, Beaudoin & Poulin 2005,
// sec. 3.2; docs/model.md): within d_stick = 2 dx of
// a sticky wall's samples a sand particle is pulled towards it by
// dv = -dt k d (1 - d/d_stick) n, n the wall's outward normal, with
// k = k_max c(S)/c_wet (LD09: stickiness guided by saturation), so dry and
// fully saturated sand slide and damp sand holds. Gathers per particle.
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

// The profile d (1 - d/d_stick) peaks at d_stick/4 (at d = d_stick/2), so a
// wall with stickiness a_max (m/s^2) uses k_max = 4 a_max / d_stick.
void applyStickiness(ParticleStore& particles, const BoundaryParticles& boundary,
                     const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                     const std::vector<MaterialParams>& materials, Real stickDistance, Real dt);

}  // namespace silt

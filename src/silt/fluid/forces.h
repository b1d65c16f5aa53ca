#pragma once
// WCSPH accelerations: symmetric pressure force, Laplacian viscosity, the
// Akinci boundary pressure and friction, gravity. Writes particles.acceleration.
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

struct ForceParams {
  Vec3 gravity;
  Real smoothingLength;  // h = h_s / 2
  Real speedOfSound;
  Real artificialViscosity;  // alpha of Monaghan 1992 / BT07 eq. 11; 0 = off
};

void computeFluidAccelerations(ParticleStore& particles, const NeighbourLists& neighbours,
                               const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                               const CubicSplineKernel& kernel, const std::vector<MaterialParams>& materials,
                               const ForceParams& params);

}  // namespace silt

#pragma once
// The accelerations that do not come from the pressure: gravity, Laplacian
// viscosity (with simulation.viscositySolver "explicit"), artificial
// viscosity and the Akinci wall friction. Overwrites
// particles.acceleration; the pressure solver adds its part after. The
// kernel gradients are the lists' (findNeighbours with the kernel).
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

struct NonPressureForceParams {
  Vec3 gravity;
  Real smoothingLength;  // h = h_s / 2
  Real speedOfSound;     // c in the artificial viscosity and the wall friction (BT07 eq. 11, Akinci eq. 11)
  Real artificialViscosity;  // alpha of Monaghan 1992 / BT07 eq. 11; 0 = off
  bool laplacianViscosity = true;  // false: the implicit viscosity solver applies it (fluid/viscosity_solver.h)
};

void computeNonPressureAccelerations(ParticleStore& particles, const NeighbourLists& neighbours,
                                     const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                                     const std::vector<MaterialParams>& materials,
                                     const NonPressureForceParams& params);

}  // namespace silt

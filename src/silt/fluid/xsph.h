#pragma once
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

// XSPH velocity smoothing (Monaghan 1989): v_i += eps sum_j (m_j / rhobar_ij)
// (v_j - v_i) W_ij. Gathers into scratch first so the result is order free.
void applyXsph(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
               Real epsilon, std::vector<Vec3>& scratch);

}  // namespace silt

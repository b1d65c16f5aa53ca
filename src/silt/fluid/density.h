#pragma once
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

// Number-density form rho_i = m_i sum_j W_ij (docs/model.md,
// Solenthaler & Pajarola 2008), plus the boundary term
// rho_0,i sum_b V_b W_ib (Akinci 2012 eq. 5), with the lists' kernel values
// (findNeighbours with the kernel). Writes particles.density.
void computeDensity(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                    const NeighbourLists& boundaryNeighbours, const std::vector<MaterialParams>& materials);

}  // namespace silt

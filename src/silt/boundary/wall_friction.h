#pragma once
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

// Per particle: the wall normal and the tangential speed that Coulomb friction
// may take from it this step, kept for rigid sand (capacity 0: no contact).
struct WallContacts {
  std::vector<Vec3> normal;
  std::vector<Real> capacity;
};

// Coulomb friction of sand against walls (ZB05 sec. 6; docs/model.md):
// the tangential velocity loses min(|v_t|, mu_b dt a_n), with a_n the normal
// part of the wall's pressure acceleration and n = -sum_b V_b grad W_ib / |.|.
//
// The contact is inelastic: a sand particle closer to a wall sample than
// contactDistance (the spacing, where a resting lattice layer sits) loses the
// velocity with which it approaches the wall, and that normal impulse adds
// mu_b |dv_n| to the tangential loss (Coulomb friction on an impulse). Dense
// granular matter does not bounce (restitution ~ 0); without this a grain
// alone on the floor bounces on the wall pressure forever.
//
// With deferRigid (LD09's rigid clusters), a rigid particle's tangential loss
// is not applied here but deferred to its cluster (projectRigidClusters): a resting block's summed lateral push must
// meet the summed friction of all its wall contacts, while each contact alone
// can only take the little tangential velocity its own particle has.
// Gathers per particle; fluid particles are untouched.
void applyWallFriction(ParticleStore& particles, const BoundaryParticles& boundary,
                       const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                       const std::vector<MaterialParams>& materials, Real contactDistance, Real dt,
                       bool deferRigid, WallContacts& deferred);

}  // namespace silt

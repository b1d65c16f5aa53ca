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

// The same contact and friction as constraints of an iterative solve (the
// joint solve of the sand's stress and the pressure, sim/stages.cpp), where
// the load that the stress carries down to the sand beside the wall must
// reach the wall friction within the step: applied once, before that solve,
// the friction sees only its own particle's approach and pressure. Each
// iteration takes the velocities `current`, and per sand particle beside a
// wall:
//   the contact: the accumulated normal velocity change N_i >= 0 that stops
//     its approach within contactDistance, N_i <- max(0, N_i - v.n);
//   the friction: the accumulated tangential change F_i, F_i <- the point of
//     the disc |F| <= mu_b (dt a_n + N_i) nearest to F_i - v_t, a_n from the
//     pressures as they now are (Coulomb's law on the impulse, ZB05 sec. 6);
// and adds the changes to both current and base. Gathers per particle.
struct WallFrictionSolveScratch {
  std::vector<Vec3> normal;       // n_i, zero where no wall is near
  std::vector<Real> friction;     // mu_b, the kernel-weighted mean of the near wall samples'
  std::vector<char> touching;     // nearest wall sample within contactDistance
  std::vector<Real> normalChange;       // N_i
  std::vector<Vec3> tangentialChange;   // F_i
};

void beginWallFrictionSolve(const ParticleStore& particles, const BoundaryParticles& boundary,
                            const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                            const std::vector<MaterialParams>& materials, Real contactDistance,
                            WallFrictionSolveScratch& scratch);
void wallFrictionIteration(const ParticleStore& particles, const BoundaryParticles& boundary,
                           const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                           const std::vector<MaterialParams>& materials, Real dt, std::vector<Vec3>& current,
                           std::vector<Vec3>& base, WallFrictionSolveScratch& scratch);

}  // namespace silt

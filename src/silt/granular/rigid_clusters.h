#pragma once
// Rigid clusters (LD09 sec. 2, fig. 2a; docs/model.md):
// rigid sand particles closer than h' are joined by union-find; each
// cluster's velocities are projected onto one rigid motion that keeps the
// cluster's linear and angular momentum.
#include <vector>

#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

struct ClusterScratch {
  std::vector<std::uint32_t> parent;
};

// Writes particles.cluster: the cluster index (0, 1, ... in storage order of
// each cluster's first member) for rigid sand, -1 otherwise. Returns the count.
int findRigidClusters(ParticleStore& particles, const NeighbourLists& neighbours,
                      const std::vector<MaterialParams>& materials, ClusterScratch& scratch);

// v_i <- v_cm + omega x r_i with omega = I^-1 L (mass-weighted inertia plus
// each particle's own (2/5) m r_p^2), for every cluster.
//
// Then Coulomb friction of the walls on the cluster as one rigid body: each
// member i with frictionCapacity[i] > 0 is a contact with normal
// contactNormal[i] whose tangential impulse is at most m_i capacity_i (the
// Coulomb bound of applyWallFriction). Sequential impulses (Box2D's solver,
// Catto 2005): each sweep asks every contact for the impulse that stops the
// tangential velocity of its point, clamps the contact's accumulated impulse
// to its disc, and applies the change to v_cm and omega. Empty arrays: no
// wall contacts.
void projectRigidClusters(ParticleStore& particles, int clusterCount, Real particleRadius,
                          const std::vector<Vec3>& contactNormal, const std::vector<Real>& frictionCapacity);

}  // namespace silt

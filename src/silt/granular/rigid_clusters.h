#pragma once
// Rigid clusters (LD09 sec. 2, fig. 2a; physics.md decision 7 and sec. 5.3a):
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
// each particle's own (2/5) m r_p^2), for every cluster of two or more.
void projectRigidClusters(ParticleStore& particles, int clusterCount, Real particleRadius);

}  // namespace silt

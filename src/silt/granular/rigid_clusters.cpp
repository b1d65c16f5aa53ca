#include "silt/granular/rigid_clusters.h"

#include <Eigen/LU>

namespace silt {
namespace {
std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}
}  // namespace

int findRigidClusters(ParticleStore& particles, const NeighbourLists& neighbours,
                      const std::vector<MaterialParams>& materials, ClusterScratch& scratch) {
  const std::size_t n = particles.size();
  auto& parent = scratch.parent;
  parent.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = std::uint32_t(i);
  // Serial union in storage order: the same clusters for any thread count.
  for (std::size_t i = 0; i < n; ++i) {
    if (!particles.rigid[i]) continue;
    const MaterialParams& mi = materials[particles.material[i]];
    const Real range2 = mi.clusterRange * mi.clusterRange;
    for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
      const std::uint32_t j = neighbours.index[k];
      if (j <= i || !particles.rigid[j] || particles.material[j] != particles.material[i]) continue;
      if ((particles.position[i] - particles.position[j]).squaredNorm() >= range2) continue;
      const std::uint32_t a = findRoot(parent, std::uint32_t(i)), b = findRoot(parent, j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::int32_t> label(n, -1);
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    particles.cluster[i] = -1;
    if (!particles.rigid[i]) continue;
    const std::uint32_t root = findRoot(parent, std::uint32_t(i));
    if (label[root] < 0) label[root] = count++;
    particles.cluster[i] = label[root];
  }
  return count;
}

void projectRigidClusters(ParticleStore& particles, int clusterCount, Real particleRadius) {
  const std::size_t n = particles.size();
  std::vector<double> mass(clusterCount, 0);
  std::vector<Vec3d> centre(clusterCount, Vec3d::Zero()), momentum(clusterCount, Vec3d::Zero()),
      angular(clusterCount, Vec3d::Zero());
  std::vector<Eigen::Matrix3d> inertia(clusterCount, Eigen::Matrix3d::Zero());
  std::vector<int> members(clusterCount, 0);
  // Serial sums in storage order, in double: exact enough and order-fixed.
  for (std::size_t i = 0; i < n; ++i) {
    const int c = particles.cluster[i];
    if (c < 0) continue;
    const double m = particles.mass[i];
    mass[c] += m;
    centre[c] += m * particles.position[i].cast<double>();
    momentum[c] += m * particles.velocity[i].cast<double>();
    ++members[c];
  }
  for (int c = 0; c < clusterCount; ++c) centre[c] /= mass[c];
  const double ownInertia = 0.4 * double(particleRadius) * double(particleRadius);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = particles.cluster[i];
    if (c < 0) continue;
    const double m = particles.mass[i];
    const Vec3d r = particles.position[i].cast<double>() - centre[c];
    angular[c] += m * r.cross(particles.velocity[i].cast<double>());
    inertia[c] += m * ((r.squaredNorm() + ownInertia) * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  std::vector<Vec3d> omega(clusterCount), velocity(clusterCount);
  for (int c = 0; c < clusterCount; ++c) {
    velocity[c] = momentum[c] / mass[c];
    omega[c] = inertia[c].inverse() * angular[c];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int c = particles.cluster[i];
    if (c < 0 || members[c] < 2) continue;
    const Vec3d r = particles.position[i].cast<double>() - centre[c];
    particles.velocity[i] = (velocity[c] + omega[c].cross(r)).cast<Real>();
  }
}

}  // namespace silt

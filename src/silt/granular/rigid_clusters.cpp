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
// Sequential impulses over the wall contacts of all clusters, in storage
// order (serial, so the same for any thread count). A few sweeps suffice:
// the contacts of a resting or sliding body share one velocity.
constexpr int kFrictionSweeps = 8;

void applyContactFriction(const ParticleStore& particles, const std::vector<Vec3d>& centre,
                          const std::vector<double>& mass, const std::vector<Eigen::Matrix3d>& inverseInertia,
                          const std::vector<Vec3>& contactNormal, const std::vector<Real>& frictionCapacity,
                          std::vector<Vec3d>& velocity, std::vector<Vec3d>& omega) {
  struct Contact {
    std::size_t particle;
    Vec3d normal;
    double bound;  // the largest tangential impulse (Coulomb)
    Vec3d impulse = Vec3d::Zero();
  };
  std::vector<Contact> contacts;
  for (std::size_t i = 0; i < frictionCapacity.size(); ++i)
    if (particles.cluster[i] >= 0 && frictionCapacity[i] > 0)
      contacts.push_back({i, contactNormal[i].cast<double>(), double(particles.mass[i]) * frictionCapacity[i]});
  if (contacts.empty()) return;
  for (int sweep = 0; sweep < kFrictionSweeps; ++sweep) {
    for (Contact& contact : contacts) {
      const int c = particles.cluster[contact.particle];
      const Vec3d r = particles.position[contact.particle].cast<double>() - centre[c];
      const Vec3d u = velocity[c] + omega[c].cross(r);
      const Vec3d slip = u - u.dot(contact.normal) * contact.normal;
      const double slipSpeed = slip.norm();
      if (slipSpeed <= 0) continue;
      const Vec3d t = slip / slipSpeed;
      const Vec3d rt = r.cross(t);
      const double effectiveInverseMass = 1 / mass[c] + rt.dot(inverseInertia[c] * rt);
      Vec3d target = contact.impulse - (slipSpeed / effectiveInverseMass) * t;  // stops the point's slip
      target -= target.dot(contact.normal) * contact.normal;
      const double size = target.norm();
      if (size > contact.bound) target *= contact.bound / size;  // the Coulomb disc
      const Vec3d change = target - contact.impulse;
      contact.impulse = target;
      velocity[c] += change / mass[c];
      omega[c] += inverseInertia[c] * r.cross(change);
    }
  }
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

void projectRigidClusters(ParticleStore& particles, int clusterCount, Real particleRadius,
                          const std::vector<Vec3>& contactNormal, const std::vector<Real>& frictionCapacity) {
  const std::size_t n = particles.size();
  std::vector<double> mass(clusterCount, 0);
  std::vector<Vec3d> centre(clusterCount, Vec3d::Zero()), momentum(clusterCount, Vec3d::Zero()),
      angular(clusterCount, Vec3d::Zero());
  std::vector<Eigen::Matrix3d> inertia(clusterCount, Eigen::Matrix3d::Zero());
  // Serial sums in storage order, in double: exact enough and order-fixed.
  for (std::size_t i = 0; i < n; ++i) {
    const int c = particles.cluster[i];
    if (c < 0) continue;
    const double m = particles.mass[i];
    mass[c] += m;
    centre[c] += m * particles.position[i].cast<double>();
    momentum[c] += m * particles.velocity[i].cast<double>();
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
  std::vector<Eigen::Matrix3d> inverseInertia(clusterCount);
  for (int c = 0; c < clusterCount; ++c) {
    velocity[c] = momentum[c] / mass[c];
    inverseInertia[c] = inertia[c].inverse();
    omega[c] = inverseInertia[c] * angular[c];
  }
  applyContactFriction(particles, centre, mass, inverseInertia, contactNormal, frictionCapacity, velocity, omega);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int c = particles.cluster[i];
    if (c < 0) continue;
    const Vec3d r = particles.position[i].cast<double>() - centre[c];
    particles.velocity[i] = (velocity[c] + omega[c].cross(r)).cast<Real>();
  }
}

}  // namespace silt

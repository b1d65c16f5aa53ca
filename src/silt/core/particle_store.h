#pragma once
// The particle store: one row per particle of any phase, structure of arrays,
// stable ids that survive reordering and removal (architecture.md).
#include <algorithm>
#include <cstddef>
#include <vector>

#include "silt/core/types.h"

namespace silt {

struct ParticleStore {
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<Vec3> acceleration;
  std::vector<Real> mass;
  std::vector<Real> density;
  std::vector<Real> pressure;            // the pressure that acts this step, Pa (read by sand, walls, frames)
  std::vector<Real> densityPressure;     // DFSPH: the constant-density solve's pressure, its next warm start
  std::vector<Real> divergencePressure;  // DFSPH: the divergence-free solve's pressure, its next warm start
  std::vector<MaterialIndex> material;
  std::vector<ParticleId> id;
  std::vector<std::uint8_t> rigid;     // sand that passed the rigid test this step (LD09 eq. 5)
  std::vector<std::int32_t> cluster;   // rigid cluster index, -1 if none
  std::vector<double> storedWater;        // water mass in a sand particle's pores, kg (double: conserved to 1e-9)
  std::vector<Real> saturation;           // S = storedWater / (rho_w phi V)
  std::vector<Real> cohesion;             // c(S), Pa (in the sqrt(3) sigma_s law)
  std::vector<Real> frictionCoefficient;  // mu_f'(S)
  std::vector<Real> viscosity;            // kinematic viscosity, m^2/s (mud: mu'(S)/rho_0 added)
  std::vector<Mat3> granularStress;       // druckerPrager sand: the deviatoric stress it carries, Pa (tension positive)
  std::vector<Real> porePressure;         // saturated sand: the pore water's pressure p_w, Pa (porous/pore_pressure.h)

  ParticleId nextId = 0;

  std::size_t size() const { return position.size(); }

  // Calls f(column) for every column, so that append, removal and reordering
  // never forget one. A stage that adds a column adds it here.
  template <typename F>
  void forEachColumn(F&& f) {
    f(position); f(velocity); f(acceleration); f(mass);
    f(density); f(pressure); f(densityPressure); f(divergencePressure); f(material); f(id); f(rigid); f(cluster);
    f(storedWater); f(saturation); f(cohesion); f(frictionCoefficient); f(viscosity); f(granularStress);
    f(porePressure);
  }

  // Appends one particle with a fresh stable id; derived columns start at zero.
  ParticleId add(const Vec3& x, const Vec3& v, Real m, MaterialIndex mat) {
    position.push_back(x);
    velocity.push_back(v);
    acceleration.push_back(Vec3::Zero());
    mass.push_back(m);
    density.push_back(Real(0));
    pressure.push_back(Real(0));
    densityPressure.push_back(Real(0));
    divergencePressure.push_back(Real(0));
    material.push_back(mat);
    id.push_back(nextId);
    rigid.push_back(0);
    cluster.push_back(-1);
    storedWater.push_back(0);
    saturation.push_back(0);
    cohesion.push_back(0);
    frictionCoefficient.push_back(0);
    viscosity.push_back(0);
    granularStress.push_back(Mat3::Zero());
    porePressure.push_back(Real(0));
    return nextId++;
  }

  // Removes the rows whose flag is set, keeping the order of the others.
  void removeFlagged(const std::vector<char>& flagged) {
    forEachColumn([&](auto& column) {
      std::size_t write = 0;
      for (std::size_t read = 0; read < column.size(); ++read)
        if (!flagged[read]) column[write++] = column[read];
      column.resize(write);
    });
  }

  // Reorders rows so that new row k is old row order[k].
  void permute(const std::vector<std::size_t>& order) {
    forEachColumn([&](auto& column) {
      using Column = std::decay_t<decltype(column)>;
      Column reordered(column.size());
      for (std::size_t k = 0; k < order.size(); ++k) reordered[k] = column[order[k]];
      column.swap(reordered);
    });
  }
};

}  // namespace silt

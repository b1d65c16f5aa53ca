#include "silt/fluid/hydrostatic_start.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>


namespace silt {
namespace {

struct Column {
  std::vector<std::pair<Real, std::size_t>> members;  // (depth along gravity, particle), top first after sorting
};

using Key = std::pair<std::int64_t, std::int64_t>;

// Columns of particles along gravity that rest on a wall, each sorted from
// the top down, and split where a gap exceeds 1.5 dx. A column whose lowest
// particle has no wall sample within 1.5 dx under it (a block in free fall, a
// drop) carries no weight, and is left out. Ordered containers: the same for
// any run.
std::vector<Column> restingColumns(const ParticleStore& ps, const std::vector<Vec3>& walls, const Vec3& down,
                                   Real spacing) {
  const Vec3 across1 = (std::abs(down.x()) < Real(0.9) ? Vec3::UnitX() : Vec3::UnitY()).cross(down).normalized();
  const Vec3 across2 = down.cross(across1);
  auto keyOf = [&](const Vec3& x) {
    return Key{std::int64_t(std::floor(x.dot(across1) / spacing)), std::int64_t(std::floor(x.dot(across2) / spacing))};
  };
  std::map<Key, Column> byKey;
  for (std::size_t i = 0; i < ps.size(); ++i) byKey[keyOf(ps.position[i])].members.push_back({ps.position[i].dot(down), i});
  std::map<Key, std::vector<Real>> wallDepths;
  for (const Vec3& x : walls) {
    const auto it = byKey.find(keyOf(x));
    if (it != byKey.end()) wallDepths[it->first].push_back(x.dot(down));
  }
  auto supported = [&](const Key& key, Real lowest) {
    const auto it = wallDepths.find(key);
    if (it == wallDepths.end()) return false;
    for (Real depth : it->second)
      if (depth > lowest && depth <= lowest + Real(1.5) * spacing) return true;
    return false;
  };
  std::vector<Column> columns;
  for (auto& entry : byKey) {
    const Key& key = entry.first;
    Column& column = entry.second;
    std::sort(column.members.begin(), column.members.end());
    Column segment;
    auto close = [&] {
      if (!segment.members.empty() && supported(key, segment.members.back().first)) columns.push_back(std::move(segment));
      segment = Column{};
    };
    for (const auto& member : column.members) {
      if (!segment.members.empty() && member.first - segment.members.back().first > Real(1.5) * spacing) close();
      segment.members.push_back(member);
    }
    close();
  }
  return columns;
}

}  // namespace

void setHydrostaticPressure(ParticleStore& ps, const std::vector<Vec3>& walls, const Vec3& gravity, Real spacing) {
  const Real g = gravity.norm();
  if (ps.size() == 0 || g <= 0) return;
  const Real area = spacing * spacing;
  for (const Column& column : restingColumns(ps, walls, gravity / g, spacing)) {
    double above = 0;  // kg
    for (const auto& [depth, i] : column.members) {
      ps.pressure[i] = Real(g * (above + 0.5 * double(ps.mass[i])) / double(area));
      above += double(ps.mass[i]);
    }
  }
}

}  // namespace silt

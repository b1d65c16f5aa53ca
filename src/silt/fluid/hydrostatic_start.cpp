#include "silt/fluid/hydrostatic_start.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace silt {

void setHydrostaticPressure(ParticleStore& ps, const Vec3& gravity, Real spacing) {
  const std::size_t n = ps.size();
  const Real g = gravity.norm();
  if (n == 0 || g <= 0) return;
  // Down along gravity, and two axes across it that name a column.
  const Vec3 down = gravity / g;
  const Vec3 across1 = (std::abs(down.x()) < Real(0.9) ? Vec3::UnitX() : Vec3::UnitY()).cross(down).normalized();
  const Vec3 across2 = down.cross(across1);
  using Key = std::pair<std::int64_t, std::int64_t>;
  std::map<Key, std::vector<std::pair<Real, std::size_t>>> columns;  // ordered: the same for any run
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = ps.position[i];
    const Key key{std::int64_t(std::floor(x.dot(across1) / spacing)), std::int64_t(std::floor(x.dot(across2) / spacing))};
    columns[key].push_back({x.dot(down), i});  // depth coordinate: larger is lower
  }
  const Real area = spacing * spacing;
  for (auto& [key, column] : columns) {
    std::sort(column.begin(), column.end());
    double above = 0;  // kg
    for (const auto& [depth, i] : column) {
      ps.pressure[i] = Real(g * (above + 0.5 * double(ps.mass[i])) / double(area));
      above += double(ps.mass[i]);
    }
  }
}

}  // namespace silt

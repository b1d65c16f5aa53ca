#include "silt/scene/fill.h"

#include <algorithm>
#include <cmath>

namespace silt {

std::vector<Vec3d> fillBox(const Vec3d& lo, const Vec3d& hi, double spacing) {
  std::vector<Vec3d> points;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::floor((hi[a] - lo[a]) / spacing + 1e-6)));
  points.reserve(std::size_t(n[0]) * n[1] * n[2]);
  // Centred in the box, so the body's volume is n * spacing on each axis.
  Vec3d start;
  for (int a = 0; a < 3; ++a) start[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * (n[a] - 1) * spacing;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) points.push_back(start + spacing * Vec3d(i, j, k));
  return points;
}

std::vector<Vec3d> fillSphere(const Vec3d& center, double radius, double spacing) {
  std::vector<Vec3d> points;
  const int n = int(std::ceil(radius / spacing)) + 1;
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const Vec3d offset = spacing * Vec3d(i, j, k);
        if (offset.norm() <= radius) points.push_back(center + offset);
      }
  if (points.empty()) points.push_back(center);
  return points;
}

std::vector<Vec3d> fillMesh(const TriangleMesh& mesh, double spacing) {
  const Vec3d lo = mesh.lowerCorner(), hi = mesh.upperCorner();
  std::vector<Vec3d> points;
  const int ny = int(std::floor((hi[1] - lo[1]) / spacing)) + 1, nz = int(std::floor((hi[2] - lo[2]) / spacing)) + 1;
  std::vector<double> crossings;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      // Offset by a irrational fraction so rays rarely hit edges or vertices exactly.
      const double y = lo[1] + (j + 0.5) * spacing + 1.234567e-7 * spacing;
      const double z = lo[2] + (k + 0.5) * spacing + 2.345678e-7 * spacing;
      crossingsAlongX(mesh, y, z, crossings);
      for (std::size_t c = 0; c + 1 < crossings.size(); c += 2) {
        const double x0 = crossings[c], x1 = crossings[c + 1];
        const int i0 = int(std::ceil((x0 - lo[0]) / spacing - 0.5)), i1 = int(std::floor((x1 - lo[0]) / spacing - 0.5));
        for (int i = i0; i <= i1; ++i) points.emplace_back(lo[0] + (i + 0.5) * spacing, y, z);
      }
    }
  return points;
}

}  // namespace silt

#include "silt/boundary/sampling.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace silt {
namespace {

// Merges points closer than a quarter spacing (they arise on shared edges).
std::vector<Vec3d> mergeDuplicates(const std::vector<Vec3d>& points, double spacing) {
  const double cell = 0.25 * spacing;
  std::unordered_set<std::uint64_t> seen;
  std::vector<Vec3d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const auto q = [&](int a) { return std::uint64_t(std::int64_t(std::llround(p[a] / cell)) & 0x1fffff); };
    const std::uint64_t key = q(0) | (q(1) << 21) | (q(2) << 42);
    if (seen.insert(key).second) out.push_back(p);
  }
  return out;
}

int divisions(double length, double spacing) { return std::max(1, int(std::ceil(length / spacing - 1e-9))); }

}  // namespace

VolumeSamples sampleBoxContainer(const Vec3d& lo, const Vec3d& hi, double spacing,
                                 const std::vector<std::string>& openFaces,
                                 const std::vector<std::string>& slipFaces,
                                 const std::vector<std::string>& drainFaces) {
  constexpr int kLayers = 2;  // h_s = 2 dx: a particle at dx/2 from a face reaches 1.5 dx past it
  auto named = [](const std::vector<std::string>& faces, int axis, int side) {
    const std::string name = std::string(side ? "+" : "-") + char('x' + axis);
    return std::find(faces.begin(), faces.end(), name) != faces.end();
  };
  auto isOpen = [&](int axis, int side) { return named(openFaces, axis, side); };
  // Per axis: cell centres and widths, inside [lo, hi] and in the layers beyond.
  std::vector<double> centre[3], width[3];
  std::vector<int> region[3];  // -1 below lo, 0 inside, +1 above hi
  for (int a = 0; a < 3; ++a) {
    const int n = std::max(1, int(std::lround((hi[a] - lo[a]) / spacing)));
    const double w = (hi[a] - lo[a]) / n;
    for (int k = kLayers; k >= 1; --k) {
      centre[a].push_back(lo[a] - (k - 0.5) * spacing); width[a].push_back(spacing); region[a].push_back(-1);
    }
    for (int k = 0; k < n; ++k) {
      centre[a].push_back(lo[a] + (k + 0.5) * w); width[a].push_back(w); region[a].push_back(0);
    }
    for (int k = 1; k <= kLayers; ++k) {
      centre[a].push_back(hi[a] + (k - 0.5) * spacing); width[a].push_back(spacing); region[a].push_back(1);
    }
  }
  VolumeSamples out;
  for (std::size_t i = 0; i < centre[0].size(); ++i)
    for (std::size_t j = 0; j < centre[1].size(); ++j)
      for (std::size_t k = 0; k < centre[2].size(); ++k) {
        const int r[3] = {region[0][i], region[1][j], region[2][k]};
        if (r[0] == 0 && r[1] == 0 && r[2] == 0) continue;  // the inside
        bool open = false;
        for (int a = 0; a < 3; ++a)
          if (r[a] != 0 && isOpen(a, r[a] > 0)) open = true;
        if (open) continue;
        bool slip = true;
        for (int a = 0; a < 3; ++a)
          if (r[a] != 0 && !named(slipFaces, a, r[a] > 0)) slip = false;
        out.points.emplace_back(centre[0][i], centre[1][j], centre[2][k]);
        out.volumes.push_back(width[0][i] * width[1][j] * width[2][k]);
        out.slip.push_back(slip ? 1 : 0);
        bool drain = false;
        Vec3d face(centre[0][i], centre[1][j], centre[2][k]);
        for (int a = 0; a < 3; ++a)
          if (r[a] != 0 && named(drainFaces, a, r[a] > 0)) {
            drain = true;
            face[a] = r[a] > 0 ? hi[a] : lo[a];
          }
        out.drain.push_back(drain ? 1 : 0);
        out.drainPoint.push_back(face);
      }
  return out;
}

std::vector<Vec3d> sampleBoxSurface(const Vec3d& lo, const Vec3d& hi, double spacing,
                                    const std::vector<std::string>& openFaces) {
  std::vector<Vec3d> points;
  const Vec3d size = hi - lo;
  const int n[3] = {divisions(size[0], spacing), divisions(size[1], spacing), divisions(size[2], spacing)};
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const std::string name = std::string(side ? "+" : "-") + char('x' + axis);
      if (std::find(openFaces.begin(), openFaces.end(), name) != openFaces.end()) continue;
      for (int a = 0; a <= n[u]; ++a)
        for (int b = 0; b <= n[v]; ++b) {
          Vec3d p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + size[u] * a / n[u];
          p[v] = lo[v] + size[v] * b / n[v];
          points.push_back(p);
        }
    }
  }
  return mergeDuplicates(points, spacing);
}

std::vector<Vec3d> sampleSphereSurface(const Vec3d& center, double radius, double spacing) {
  const int count = std::max(12, int(std::ceil(4 * kPi * radius * radius / (spacing * spacing))));
  const double golden = kPi * (3 - std::sqrt(5.0));
  std::vector<Vec3d> points;
  points.reserve(count);
  for (int k = 0; k < count; ++k) {
    const double y = 1 - 2 * (k + 0.5) / count, r = std::sqrt(1 - y * y), phi = golden * k;
    points.push_back(center + radius * Vec3d(r * std::cos(phi), y, r * std::sin(phi)));
  }
  return points;
}

std::vector<Vec3d> samplePlane(const Vec3d& point, const Vec3d& normal, const Vec3d& lo, const Vec3d& hi,
                               double spacing) {
  const Vec3d n = normal.normalized();
  const Vec3d helper = std::abs(n[0]) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
  const Vec3d t1 = n.cross(helper).normalized(), t2 = n.cross(t1);
  const Vec3d center = 0.5 * (lo + hi);
  const Vec3d origin = center - n.dot(center - point) * n;  // the plane point nearest the box centre
  const double reach = 0.5 * (hi - lo).norm();
  const int half = int(std::ceil(reach / spacing));
  const Vec3d margin = Vec3d::Constant(spacing);
  std::vector<Vec3d> points;
  for (int a = -half; a <= half; ++a)
    for (int b = -half; b <= half; ++b) {
      const Vec3d p = origin + (a * spacing) * t1 + (b * spacing) * t2;
      if ((p.array() >= (lo - margin).array()).all() && (p.array() <= (hi + margin).array()).all()) points.push_back(p);
    }
  return points;
}

std::vector<Vec3d> sampleMeshSurface(const TriangleMesh& mesh, double spacing) {
  std::vector<Vec3d> points;
  for (const auto& t : mesh.triangles) {
    const Vec3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = divisions(longest, spacing);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        const double u = double(i) / n, v = double(j) / n;
        points.push_back(a + u * (b - a) + v * (c - a));
      }
  }
  return mergeDuplicates(points, spacing);
}

}  // namespace silt

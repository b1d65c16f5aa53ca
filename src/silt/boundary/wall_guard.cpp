#include "silt/boundary/wall_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "silt/boundary/mesh.h"

namespace silt {
namespace {

constexpr Real kLayerDepth = 1.5;      // in dx: past a one-layer wall (mesh, sphere, plane)
constexpr Real kContainerDepth = 2.0;  // in dx: past a box container's two layers

bool isClosed(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  return !edges.empty() && std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
}

// The triangle moved depth into the solid, its normal towards the fluid.
void addTriangle(WallGuards& guards, Vec3d a, Vec3d b, Vec3d c, const Vec3d& towardsFluid, double depth,
                 int boundary, int face, int mesh = -1) {
  Vec3d n = (b - a).cross(c - a);
  if (n.norm() <= 0) return;
  n.normalize();
  if (n.dot(towardsFluid) < 0) {
    std::swap(b, c);
    n = -n;
  }
  const Vec3d shift = -depth * n;
  guards.triangles.push_back({(a + shift).cast<Real>(), (b + shift).cast<Real>(), (c + shift).cast<Real>(),
                              n.cast<Real>(), boundary, face, mesh});
}

void addBoxContainer(WallGuards& guards, const BoundarySpec& spec, double dx, int boundary) {
  const Vec3d lo = spec.shape.min, hi = spec.shape.max;
  auto isOpen = [&](int axis, int side) {
    const std::string name = std::string(side ? "+" : "-") + char('x' + axis);
    return std::find(spec.openFaces.begin(), spec.openFaces.end(), name) != spec.openFaces.end();
  };
  const double depth = kContainerDepth * dx;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (isOpen(axis, side)) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      // Up to the far side of a closed neighbouring face (the corners). Short of
      // an open one by the wall's depth: a splash that drops onto the rim and
      // crosses its far side there goes over the wall, not through it.
      auto extent = [&](int a, int s) { return isOpen(a, s) ? -depth : depth; };
      const double u0 = lo[u] - extent(u, 0), u1 = hi[u] + extent(u, 1);
      const double v0 = lo[v] - extent(v, 0), v1 = hi[v] + extent(v, 1);
      const double w = side ? hi[axis] : lo[axis];
      auto corner = [&](double cu, double cv) {
        Vec3d p;
        p[axis] = w;
        p[u] = cu;
        p[v] = cv;
        return p;
      };
      Vec3d inward = Vec3d::Zero();
      inward[axis] = side ? -1 : 1;
      const int face = 2 * axis + side;
      addTriangle(guards, corner(u0, v0), corner(u1, v0), corner(u1, v1), inward, depth, boundary, face);
      addTriangle(guards, corner(u0, v0), corner(u1, v1), corner(u0, v1), inward, depth, boundary, face);
    }
}

void addClosedMesh(WallGuards& guards, const TriangleMesh& mesh, const std::vector<Vec3>& initial, double dx,
                   int boundary) {
  // Outward normals: the signed volume is positive for counter-clockwise faces.
  double volume = 0;
  for (const auto& t : mesh.triangles)
    volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  const double outward = volume >= 0 ? 1 : -1;
  // Which side holds fluid: the initial particles near the mesh vote.
  const Vec3d lo = mesh.lowerCorner().array() - 4 * dx, hi = mesh.upperCorner().array() + 4 * dx;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    const Vec3d p = initial[i].cast<double>();
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) near.push_back(i);
  }
  const std::size_t stride = std::max<std::size_t>(1, near.size() / 500);
  int inside = 0, outside = 0;
  for (std::size_t k = 0; k < near.size(); k += stride)
    (insideClosedMesh(mesh, initial[near[k]].cast<double>()) ? inside : outside)++;
  const double towardsFluid = inside > outside ? -outward : outward;
  const int index = int(guards.meshes.size());
  guards.meshes.push_back({mesh, inside > outside});
  for (const auto& t : mesh.triangles) {
    const Vec3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3d n = (b - a).cross(c - a);
    addTriangle(guards, a, b, c, towardsFluid * n, kLayerDepth * dx, boundary, -1, index);
  }
}

void buildGrid(WallGuards& g, double supportRadius) {
  if (g.triangles.empty()) return;
  const Real reach = Real(supportRadius);  // a step moves a particle far less than this
  Vec3 lo = Vec3::Constant(std::numeric_limits<Real>::max()), hi = -lo;
  for (const auto& t : g.triangles) {
    lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
    hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
  }
  lo.array() -= reach;
  hi.array() += reach;
  const Real extent = (hi - lo).maxCoeff();
  g.cellSize = std::max(reach, extent / 128);
  g.origin = lo;
  for (int a = 0; a < 3; ++a) g.cells[a] = std::max(1, int(std::ceil((hi[a] - lo[a]) / g.cellSize)));
  const std::size_t cellCount = std::size_t(g.cells[0]) * g.cells[1] * g.cells[2];
  auto range = [&](const GuardTriangle& t, int a, int& c0, int& c1) {
    const Real tMin = std::min({t.a[a], t.b[a], t.c[a]}) - reach, tMax = std::max({t.a[a], t.b[a], t.c[a]}) + reach;
    c0 = std::clamp(int(std::floor((tMin - g.origin[a]) / g.cellSize)), 0, g.cells[a] - 1);
    c1 = std::clamp(int(std::floor((tMax - g.origin[a]) / g.cellSize)), 0, g.cells[a] - 1);
  };
  // Counting sort of (cell, triangle) pairs.
  std::vector<std::uint32_t> count(cellCount + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      for (std::size_t c = 0; c < cellCount; ++c) count[c + 1] += count[c];
      g.cellStart = count;
      g.cellTriangles.resize(count[cellCount]);
    }
    for (std::uint32_t k = 0; k < g.triangles.size(); ++k) {
      int r[3][2];
      for (int a = 0; a < 3; ++a) range(g.triangles[k], a, r[a][0], r[a][1]);
      for (int z = r[2][0]; z <= r[2][1]; ++z)
        for (int y = r[1][0]; y <= r[1][1]; ++y)
          for (int x = r[0][0]; x <= r[0][1]; ++x) {
            const std::size_t c = (std::size_t(z) * g.cells[1] + y) * g.cells[0] + x;
            if (pass == 0) ++count[c + 1];
            else g.cellTriangles[count[c]++] = k;
          }
    }
  }
}

// Does the step from x0 to x1 pass the triangle from the fluid side?
bool crosses(const GuardTriangle& t, const Vec3& x0, const Vec3& x1, Vec3& crossing) {
  const Real s0 = t.normal.dot(x0 - t.a), s1 = t.normal.dot(x1 - t.a);
  if (!(s0 >= 0 && s1 < 0)) return false;
  const Vec3 p = x0 + (s0 / (s0 - s1)) * (x1 - x0);
  const Vec3* v[3] = {&t.a, &t.b, &t.c};
  for (int k = 0; k < 3; ++k) {
    const Vec3 edge = *v[(k + 1) % 3] - *v[k];
    if (edge.cross(p - *v[k]).dot(t.normal) < -Real(1e-6) * edge.squaredNorm()) return false;
  }
  crossing = p;
  return true;
}

}  // namespace

WallGuards buildWallGuards(const Scene& scene, const std::vector<Vec3>& initialPositions, double spacing,
                           double supportRadius) {
  WallGuards g;
  for (std::size_t k = 0; k < scene.boundaries.size(); ++k) {
    const BoundarySpec& b = scene.boundaries[k];
    const int index = int(k);
    switch (b.shape.kind) {
      case ShapeSpec::Kind::Box:
        g.wallNames.push_back("box container");
        addBoxContainer(g, b, spacing, index);
        break;
      case ShapeSpec::Kind::Sphere: {
        g.wallNames.push_back("sphere");
        const Vec3d c = b.shape.center;
        const double r = b.shape.radius;
        int inside = 0, outside = 0;
        for (const Vec3& p : initialPositions) {
          const double d = (p.cast<double>() - c).norm();
          if (d < r) ++inside;
          else if (d < r + 4 * spacing) ++outside;
        }
        const bool fluidInside = inside > outside;
        const double moved = fluidInside ? r + kLayerDepth * spacing : r - kLayerDepth * spacing;
        if (moved > 0) g.spheres.push_back({c.cast<Real>(), Real(moved), fluidInside, index});
        break;
      }
      case ShapeSpec::Kind::Plane: {
        g.wallNames.push_back("plane");
        Vec3d n = b.shape.normal.normalized();
        int above = 0, below = 0;
        for (const Vec3& p : initialPositions) (n.dot(p.cast<double>() - b.shape.point) >= 0 ? above : below)++;
        if (below > above) n = -n;
        g.planes.push_back({(b.shape.point - kLayerDepth * spacing * n).cast<Real>(), n.cast<Real>(), index});
        break;
      }
      case ShapeSpec::Kind::Mesh: {
        g.wallNames.push_back("mesh " + b.shape.meshFile);
        TriangleMesh mesh = readMesh(b.shape.meshPath);
        transformMesh(mesh, b.shape.transform);
        if (isClosed(mesh)) addClosedMesh(g, mesh, initialPositions, spacing, index);
        else ++g.unguardedMeshes;
        break;
      }
    }
  }
  buildGrid(g, supportRadius);
  return g;
}

std::optional<WallEscape> findWallEscape(const WallGuards& g, const std::vector<Vec3>& position,
                                         const std::vector<Vec3>& velocity, Real dt) {
  if (g.empty()) return std::nullopt;
  const std::size_t n = position.size();
  // Which guard, if any, particle i's step passes (-1: none); k indexes
  // triangles, then spheres, then planes.
  auto passes = [&](std::size_t i, Vec3& crossing) -> long {
    const Vec3& x1 = position[i];
    const Vec3 x0 = x1 - dt * velocity[i];
    if (!g.triangles.empty()) {
      int c[3];
      bool inGrid = true;
      for (int a = 0; a < 3; ++a) {
        c[a] = int(std::floor((x1[a] - g.origin[a]) / g.cellSize));
        inGrid = inGrid && c[a] >= 0 && c[a] < g.cells[a];
      }
      if (inGrid) {
        const std::size_t cell = (std::size_t(c[2]) * g.cells[1] + c[1]) * g.cells[0] + c[0];
        for (std::uint32_t s = g.cellStart[cell]; s < g.cellStart[cell + 1]; ++s) {
          const GuardTriangle& t = g.triangles[g.cellTriangles[s]];
          if (!crosses(t, x0, x1, crossing)) continue;
          if (t.mesh >= 0) {
            const GuardMesh& m = g.meshes[t.mesh];
            if (insideClosedMesh(m.mesh, x1.cast<double>()) == m.fluidInside) continue;  // still on the fluid side
          }
          return long(g.cellTriangles[s]);
        }
      }
    }
    const long base = long(g.triangles.size());
    for (std::size_t s = 0; s < g.spheres.size(); ++s) {
      const GuardSphere& sp = g.spheres[s];
      const Real d0 = (x0 - sp.center).norm(), d1 = (x1 - sp.center).norm();
      const bool passed = sp.fluidInside ? (d0 <= sp.radius && d1 > sp.radius) : (d0 >= sp.radius && d1 < sp.radius);
      if (passed) {
        crossing = sp.center + sp.radius * (x1 - sp.center).normalized();
        return base + long(s);
      }
    }
    for (std::size_t s = 0; s < g.planes.size(); ++s) {
      const GuardPlane& pl = g.planes[s];
      const Real s0 = pl.normal.dot(x0 - pl.point), s1 = pl.normal.dot(x1 - pl.point);
      if (s0 >= 0 && s1 < 0) {
        crossing = x0 + (s0 / (s0 - s1)) * (x1 - x0);
        return base + long(g.spheres.size() + s);
      }
    }
    return -1;
  };
  std::size_t first = n;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 crossing;
    if (i < first && passes(i, crossing) >= 0) first = std::min(first, i);
  }
  if (first == n) return std::nullopt;
  WallEscape e;
  e.particle = first;
  e.to = position[first];
  e.from = e.to - dt * velocity[first];
  const long k = passes(first, e.crossing);
  const long triangles = long(g.triangles.size()), spheres = long(g.spheres.size());
  if (k < triangles) {
    e.boundary = g.triangles[k].boundary;
    e.face = g.triangles[k].face;
  } else if (k < triangles + spheres) {
    e.boundary = g.spheres[k - triangles].boundary;
    e.face = -1;
  } else {
    e.boundary = g.planes[k - triangles - spheres].boundary;
    e.face = -1;
  }
  return e;
}

}  // namespace silt

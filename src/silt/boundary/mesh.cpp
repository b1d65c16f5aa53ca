#include "silt/boundary/mesh.h"

#include "silt/core/ply.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace silt {
namespace {

TriangleMesh parseObj(const std::string& bytes, const std::string& path) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.mtl_search_path = "";
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(bytes, "", config))
    throw MeshError(path + ": cannot read OBJ mesh: " + reader.Error());
  TriangleMesh mesh;
  const auto& v = reader.GetAttrib().vertices;
  for (std::size_t k = 0; k + 2 < v.size(); k += 3) mesh.vertices.emplace_back(v[k], v[k + 1], v[k + 2]);
  for (const auto& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (std::size_t k = 0; k + 2 < idx.size(); k += 3)
      mesh.triangles.push_back({idx[k].vertex_index, idx[k + 1].vertex_index, idx[k + 2].vertex_index});
  }
  return mesh;
}

TriangleMesh parsePly(const std::string& bytes, const std::string& path) {
  ply::File file;
  try {
    file = ply::decode(bytes, path);
  } catch (const ply::Error& e) {
    throw MeshError(e.what());
  }
  TriangleMesh mesh;
  if (const ply::Element* vertex = file.find("vertex")) {
    const ply::Property* axis[3] = {vertex->find("x"), vertex->find("y"), vertex->find("z")};
    // Without its coordinates a vertex row takes no bytes, so its count is
    // bounded by nothing in the file (a fuzzed header asked for 89 million).
    for (int a = 0; a < 3; ++a)
      if (vertex->count > 0 && (!axis[a] || axis[a]->isList))
        throw MeshError(path + ": PLY vertex element has no scalar property '" + "xyz"[a] + "'");
    mesh.vertices.assign(vertex->count, Vec3d(0, 0, 0));
    for (int a = 0; a < 3; ++a)
      for (std::size_t k = 0; k < vertex->count; ++k) mesh.vertices[k][a] = axis[a]->values[k];
  }
  if (const ply::Element* face = file.find("face")) {
    const ply::Property* ids = face->find("vertex_indices");
    if (!ids) ids = face->find("vertex_index");
    if (ids && ids->isList && face->count > 0)
      for (std::size_t k = 0; k < face->count; ++k) {
        // Polygons are fan-triangulated. Out-of-range indices are refused by
        // parseMesh; keep the conversion defined.
        auto index = [&](std::size_t i) {
          const double value = ids->values[i];
          return std::isfinite(value) && std::abs(value) < 2e9 ? int(value) : -1;
        };
        const std::size_t first = ids->rowStart[k], end = ids->rowStart[k + 1];
        for (std::size_t t = first + 1; t + 1 < end; ++t) mesh.triangles.push_back({index(first), index(t), index(t + 1)});
      }
  }
  return mesh;
}

}  // namespace

Vec3d TriangleMesh::lowerCorner() const {
  Vec3d lo = Vec3d::Constant(1e300);
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}
Vec3d TriangleMesh::upperCorner() const {
  Vec3d hi = Vec3d::Constant(-1e300);
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

TriangleMesh readMesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open the mesh file");
  std::stringstream bytes;
  bytes << in.rdbuf();
  return parseMesh(bytes.str(), ext == ".obj" ? "obj" : "ply", path);
}

TriangleMesh parseMesh(const std::string& bytes, const std::string& format, const std::string& path) {
  TriangleMesh mesh = format == "obj" ? parseObj(bytes, path) : parsePly(bytes, path);
  if (mesh.triangles.empty()) throw MeshError(path + ": the mesh has no triangles");
  for (const auto& t : mesh.triangles)
    for (int i : t)
      if (i < 0 || std::size_t(i) >= mesh.vertices.size())
        throw MeshError(path + ": a face refers to vertex " + std::to_string(i) + " but the mesh has " +
                        std::to_string(mesh.vertices.size()) + " vertices");
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) throw MeshError(path + ": a vertex is not finite");
  return mesh;
}

namespace {
// Where the line (y, z) = const crosses the triangle, if it does: a 2D
// barycentric test in the (y, z) plane, then the x of the crossing.
bool crossingX(const TriangleMesh& mesh, const std::array<int, 3>& t, double y, double z, double& x) {
  const Vec3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
  if (y < std::min({a[1], b[1], c[1]}) || y > std::max({a[1], b[1], c[1]}) || z < std::min({a[2], b[2], c[2]}) ||
      z > std::max({a[2], b[2], c[2]}))
    return false;
  const double d = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
  if (std::abs(d) < 1e-300) return false;
  const double u = ((y - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (z - a[2])) / d;
  const double v = ((b[1] - a[1]) * (z - a[2]) - (y - a[1]) * (b[2] - a[2])) / d;
  if (u < 0 || v < 0 || u + v > 1) return false;
  x = a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]);
  return true;
}
}  // namespace

void crossingsAlongX(const TriangleMesh& mesh, double y, double z, std::vector<double>& xs) {
  xs.clear();
  double x;
  for (const auto& t : mesh.triangles)
    if (crossingX(mesh, t, y, z, x)) xs.push_back(x);
  std::sort(xs.begin(), xs.end());
}

bool insideClosedMesh(const TriangleMesh& mesh, const Vec3d& p) {
  const double size = (mesh.upperCorner() - mesh.lowerCorner()).norm();
  const double y = p.y() + 1.234567e-7 * size, z = p.z() + 2.345678e-7 * size;
  int beyond = 0;
  double x;
  for (const auto& t : mesh.triangles)
    if (crossingX(mesh, t, y, z, x) && x > p.x()) ++beyond;
  return beyond % 2 == 1;
}

void transformMesh(TriangleMesh& mesh, const Transform& transform) {
  for (auto& v : mesh.vertices) v = transform.apply(v);
}

}  // namespace silt

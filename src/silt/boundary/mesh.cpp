#include "silt/boundary/mesh.h"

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

// Size in bytes of a PLY scalar type, 0 if unknown.
int plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double readBinaryScalar(std::istream& in, const std::string& t, bool bigEndian, const std::string& path) {
  unsigned char bytes[8];
  const int n = plyTypeSize(t);
  if (!in.read(reinterpret_cast<char*>(bytes), n)) throw MeshError(path + ": PLY data ends early");
  if (bigEndian) std::reverse(bytes, bytes + n);
  if (t == "char" || t == "int8") return double(*reinterpret_cast<std::int8_t*>(bytes));
  if (t == "uchar" || t == "uint8") return double(bytes[0]);
  if (t == "short" || t == "int16") { std::int16_t v; std::memcpy(&v, bytes, 2); return v; }
  if (t == "ushort" || t == "uint16") { std::uint16_t v; std::memcpy(&v, bytes, 2); return v; }
  if (t == "int" || t == "int32") { std::int32_t v; std::memcpy(&v, bytes, 4); return v; }
  if (t == "uint" || t == "uint32") { std::uint32_t v; std::memcpy(&v, bytes, 4); return v; }
  if (t == "float" || t == "float32") { float v; std::memcpy(&v, bytes, 4); return v; }
  double v; std::memcpy(&v, bytes, 8); return v;
}

struct PlyProperty {
  std::string name, type, countType;  // countType set for lists
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

TriangleMesh parsePly(const std::string& bytes, const std::string& path) {
  std::istringstream in(bytes, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) throw MeshError(path + ": not a PLY file (first line is not 'ply')");
  std::string format;
  std::vector<PlyElement> elements;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") words >> format;
    else if (word == "element") {
      PlyElement e;
      long long count = -1;
      words >> e.name >> count;
      if (count < 0 || count > 500000000) throw MeshError(path + ": PLY element '" + e.name + "' has a bad count");
      e.count = std::size_t(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw MeshError(path + ": PLY property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") words >> p.countType >> p.type >> p.name;
      else { p.type = type; words >> p.name; }
      if (plyTypeSize(p.type) == 0 || (!p.countType.empty() && plyTypeSize(p.countType) == 0))
        throw MeshError(path + ": PLY property '" + p.name + "' has an unknown type");
      elements.back().properties.push_back(p);
    } else if (word == "end_header") break;
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw MeshError(path + ": PLY format '" + format + "' is not ascii or binary");
  const bool ascii = format == "ascii", bigEndian = format == "binary_big_endian";
  TriangleMesh mesh;
  auto scalar = [&](const std::string& type) -> double {
    if (!ascii) return readBinaryScalar(in, type, bigEndian, path);
    double v;
    if (!(in >> v)) throw MeshError(path + ": PLY data ends early or is not a number");
    return v;
  };
  for (const auto& e : elements) {
    if (e.properties.empty()) continue;  // nothing to read (and no vertices from nothing)
    for (std::size_t k = 0; k < e.count; ++k) {
      Vec3d vertex(0, 0, 0);
      for (const auto& p : e.properties) {
        if (p.countType.empty()) {
          const double v = scalar(p.type);
          if (e.name == "vertex") {
            if (p.name == "x") vertex[0] = v;
            else if (p.name == "y") vertex[1] = v;
            else if (p.name == "z") vertex[2] = v;
          }
        } else {
          const double n = scalar(p.countType);
          if (!(n >= 0 && n <= 1000)) throw MeshError(path + ": PLY list of bad length");  // NaN too
          std::vector<int> ids(static_cast<std::size_t>(n));
          for (auto& id : ids) {
            const double value = scalar(p.type);
            // Out-of-range indices are rejected by the caller; keep the conversion defined.
            id = std::isfinite(value) && std::abs(value) < 2e9 ? int(value) : -1;
          }
          if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index"))
            for (std::size_t t = 1; t + 1 < ids.size(); ++t) mesh.triangles.push_back({ids[0], ids[t], ids[t + 1]});
        }
      }
      if (e.name == "vertex") mesh.vertices.push_back(vertex);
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

void transformMesh(TriangleMesh& mesh, const Transform& transform) {
  for (auto& v : mesh.vertices) v = transform.apply(v);
}

}  // namespace silt

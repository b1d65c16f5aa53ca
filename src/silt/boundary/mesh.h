#pragma once
// Triangle meshes read from OBJ (tinyobjloader) and PLY (ASCII or binary).
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "silt/core/types.h"
#include "silt/scene/scene.h"

namespace silt {

struct TriangleMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 3>> triangles;

  Vec3d lowerCorner() const;
  Vec3d upperCorner() const;
};

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a mesh by its extension (.obj or .ply). Polygons are fan-triangulated.
TriangleMesh readMesh(const std::string& path);

// Parses mesh bytes ("obj" or "ply"); path is for messages. Throws MeshError
// on anything malformed: no triangles, an index out of range, a non-finite vertex.
TriangleMesh parseMesh(const std::string& bytes, const std::string& format, const std::string& path);

// The x of every crossing of the line (y, z) = const with the mesh, sorted.
// The one ray test: fills walk these crossings in pairs, and the inside test
// counts them. Callers keep the line off edges and vertices by nudging y and z
// by an irrational fraction of their scale.
void crossingsAlongX(const TriangleMesh& mesh, double y, double z, std::vector<double>& xs);

// Inside a closed mesh: an odd number of crossings on the +x ray from p
// (nudged off edges by 1e-7 of the mesh's size).
bool insideClosedMesh(const TriangleMesh& mesh, const Vec3d& p);

// Applies a scene transform to every vertex.
void transformMesh(TriangleMesh& mesh, const Transform& transform);

}  // namespace silt

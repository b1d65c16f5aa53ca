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

// Applies a scene transform to every vertex.
void transformMesh(TriangleMesh& mesh, const Transform& transform);

}  // namespace silt

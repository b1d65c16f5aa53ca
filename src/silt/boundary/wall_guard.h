#pragma once
// Wall guards: detect a particle that passes through a wall (issue 5, "when
// the physics goes wrong"). Each wall is a surface oriented towards the side
// the fluid is on; a particle escapes when, in one step, it crosses that
// surface moved a depth d into the solid (past the wall's far side). Moving
// inside the wall's layer and back is not an escape; only passing through is.
//   box container: each closed face, d = 2 dx (its two sample layers);
//   closed mesh, sphere, plane: d = 1.5 dx (one sample layer).
// Open meshes are not guarded (both of their sides may hold fluid).
#include <optional>
#include <string>
#include <vector>

#include "silt/boundary/mesh.h"
#include "silt/core/types.h"
#include "silt/scene/scene.h"

namespace silt {

struct GuardTriangle {
  Vec3 a, b, c;  // already moved d into the solid
  Vec3 normal;   // unit, towards the fluid
  int boundary;  // index in scene.boundaries
  int face;      // box faces 0..5 = -x +x -y +y -z +z; -1 otherwise
  int mesh;      // index in WallGuards::meshes for a mesh's triangle; -1 otherwise
};

// A closed mesh: a crossing of its moved triangles counts only when the
// particle ends up on the solid side of the mesh itself (parity test), so that
// thin parts (a bunny's ear thinner than 2d) raise no false alarm.
struct GuardMesh {
  TriangleMesh mesh;
  bool fluidInside;
};

struct GuardPlane {
  Vec3 point;   // already moved d into the solid
  Vec3 normal;  // unit, towards the fluid
  int boundary;
};

struct GuardSphere {
  Vec3 center;
  Real radius;  // already moved d into the solid
  bool fluidInside;
  int boundary;
};

struct WallGuards {
  std::vector<GuardTriangle> triangles;
  std::vector<GuardSphere> spheres;
  std::vector<GuardPlane> planes;
  std::vector<GuardMesh> meshes;
  std::vector<std::string> wallNames;  // per boundary, for messages: "box container", "mesh bunny.obj", ...
  // A uniform grid over the triangles: cell -> triangle indices.
  Vec3 origin{0, 0, 0};
  Real cellSize = 1;
  int cells[3] = {0, 0, 0};
  std::vector<std::uint32_t> cellStart, cellTriangles;
  std::size_t unguardedMeshes = 0;  // open meshes, not checked

  bool empty() const { return triangles.empty() && spheres.empty() && planes.empty(); }
};

// Builds the guards of every boundary. Which side of a closed mesh, a sphere
// or a plane holds fluid is read off the initial particles near it (most of
// them decide); with none near, a mesh and a sphere are solid obstacles and a
// plane holds fluid on its normal's side.
WallGuards buildWallGuards(const Scene& scene, const std::vector<Vec3>& initialPositions, double spacing,
                           double supportRadius);

struct WallEscape {
  std::size_t particle;  // index in the store
  int boundary;
  int face;  // box face 0..5, or -1
  Vec3 from, to, crossing;
};

// The lowest-index particle whose step from (position - dt velocity) to
// position passes a guard, if any (the same answer for every thread count).
std::optional<WallEscape> findWallEscape(const WallGuards& guards, const std::vector<Vec3>& position,
                                         const std::vector<Vec3>& velocity, Real dt);

}  // namespace silt

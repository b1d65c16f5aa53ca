#pragma once
// Water and sand surfaces of a frame (the paper's section 4: a surface
// extracted with a colour field and marching cubes; the wet-sand surface
// faded in by saturation). Each phase's colour field is sampled on a sparse
// OpenVDB grid, smoothed (Gaussian passes) and meshed at c = 1/2 (OpenVDB
// volumeToMesh); the mesh is turned into a narrow-band level set
// (meshToLevelSet) written as .vdb, which Blender and Houdini open.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "silt/io/frame.h"

namespace silt {

struct SurfaceMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<float> saturation;                         // per vertex (sand), else empty

  double volume() const;  // enclosed volume, divergence theorem
  bool isClosed() const;  // every edge shared by exactly two triangles
};

struct SurfaceParams {
  double spacing = 0.01;  // particle spacing dx
  double voxel = 0;       // 0: dx / 2
  int smoothing = 1;      // Gaussian passes over the colour field (each shrinks a curved surface a little)
};

struct Surfaces {
  SurfaceMesh water, sand;
};

// Meshes the water particles (material waterMaterial, -1: none) and the sand
// particles (isSand[material]) of the frame. With a vdbPath, also writes both
// level sets there (grids "water" and "sand"); throws std::runtime_error if it cannot.
Surfaces buildSurfaces(const Frame& frame, const std::vector<bool>& isSand, int waterMaterial,
                       const SurfaceParams& params, const std::string& vdbPath = "");

// Binary little-endian PLY: vertices (with saturation where given) and triangles.
std::string encodeMeshPly(const SurfaceMesh& mesh);
// Wavefront OBJ; the saturation, where given, as a vertex colour (v x y z r g b).
std::string encodeMeshObj(const SurfaceMesh& mesh);

}  // namespace silt

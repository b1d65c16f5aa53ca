#pragma once
// Water and sand surfaces of a frame (the paper's section 4: a surface
// extracted from the particles, the wet-sand surface faded in by saturation).
// Each phase's particles are rasterised as spheres into a narrow-band level
// set (OpenVDB ParticlesToLevelSet), moved in to the particles' own volume,
// smoothed by mean-curvature flow and meshed (OpenVDB volumeToMesh). The
// level sets are also written as .vdb, which Blender and Houdini open.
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
  int smoothing = 2;      // mean-curvature passes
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

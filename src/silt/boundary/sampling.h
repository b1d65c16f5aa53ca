#pragma once
// Surface sampling of boundary shapes into boundary particles (Akinci 2012:
// one layer of samples; their volumes compensate irregular spacing).
#include <string>
#include <vector>

#include "silt/boundary/mesh.h"
#include "silt/core/types.h"

namespace silt {

struct VolumeSamples {
  std::vector<Vec3d> points;
  std::vector<double> volumes;
  std::vector<char> slip;   // 1: a sample of a frictionless face (empty: none)
  std::vector<char> drain;  // 1: a sample beyond a draining face (empty: none)
  std::vector<Vec3d> drainPoint;  // per sample: the nearest point of the draining face(s) it lies beyond
};

// A box container's walls as the continuation of the fluid lattice: two
// layers of samples outside each closed face (edges and corners included),
// each with its exact cell volume. Fluid at rest against them sees the same
// density as in its interior (docs/model.md, "Boundaries"). A sample is
// marked slip when every face it lies beyond is in slipFaces (so the floor's
// edge under a slip side wall keeps its friction), and drain when any face it
// lies beyond is in drainFaces (so the whole floor of a box drains, corners
// included).
VolumeSamples sampleBoxContainer(const Vec3d& lo, const Vec3d& hi, double spacing,
                                 const std::vector<std::string>& openFaces,
                                 const std::vector<std::string>& slipFaces = {},
                                 const std::vector<std::string>& drainFaces = {});

// The faces of an axis-aligned box, except those named in openFaces
// ("-x", "+x", "-y", "+y", "-z", "+z").
std::vector<Vec3d> sampleBoxSurface(const Vec3d& lo, const Vec3d& hi, double spacing,
                                    const std::vector<std::string>& openFaces);

// A sphere's surface, on a Fibonacci spiral.
std::vector<Vec3d> sampleSphereSurface(const Vec3d& center, double radius, double spacing);

// The part of an infinite plane that lies inside the box [lo, hi].
std::vector<Vec3d> samplePlane(const Vec3d& point, const Vec3d& normal, const Vec3d& lo, const Vec3d& hi,
                               double spacing);

// Every triangle on a barycentric lattice, duplicates (shared edges) merged.
std::vector<Vec3d> sampleMeshSurface(const TriangleMesh& mesh, double spacing);

}  // namespace silt

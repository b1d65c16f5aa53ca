#pragma once
// Initial bodies: lattice points (spacing dx, cell-centred) inside a shape.
#include <vector>

#include "silt/boundary/mesh.h"
#include "silt/core/types.h"

namespace silt {

std::vector<Vec3d> fillBox(const Vec3d& lo, const Vec3d& hi, double spacing);
std::vector<Vec3d> fillSphere(const Vec3d& center, double radius, double spacing);
// Inside a closed mesh, by the parity of ray crossings along +x per lattice row.
std::vector<Vec3d> fillMesh(const TriangleMesh& mesh, double spacing);

}  // namespace silt

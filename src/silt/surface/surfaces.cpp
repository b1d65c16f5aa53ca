#include "silt/surface/surfaces.h"

#include "silt/core/ply.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <map>
#include <mutex>
#include <sstream>

#include "silt/core/kernel.h"
#include "silt/core/neighbour_grid.h"
#include "silt/io/frame_reader.h"
#include "silt/surface/grains.h"

namespace silt {
namespace {

// OpenVDB registers its grid types once per process; this is its own global state, not ours.
void initializeOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// The colour field c(x) = sum_j V_j W(|x - x_j|) (the paper's section 4;
// Muller et al. 2003), V_j = dx^3, cubic spline of support 2 dx, sampled on a
// sparse grid of voxels around the particles. It is 1 inside the fluid and
// crosses 1/2 half a spacing past the outer particles, where the particles'
// own volume ends.
openvdb::FloatGrid::Ptr colourFieldOf(const std::vector<openvdb::Vec3R>& points, const SurfaceParams& p) {
  const double voxel = p.voxel > 0 ? p.voxel : 0.5 * p.spacing;
  openvdb::FloatGrid::Ptr field = openvdb::FloatGrid::create(0.0f);
  field->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  const CubicSplineKernel kernel(Real(2 * p.spacing));
  const double volume = p.spacing * p.spacing * p.spacing, support = 2 * p.spacing;
  const int reach = int(std::ceil(support / voxel));
  auto accessor = field->getAccessor();
  for (const auto& x : points) {
    const openvdb::Coord centre(int(std::lround(x.x() / voxel)), int(std::lround(x.y() / voxel)),
                                int(std::lround(x.z() / voxel)));
    for (int k = -reach; k <= reach; ++k)
      for (int j = -reach; j <= reach; ++j)
        for (int i = -reach; i <= reach; ++i) {
          const openvdb::Coord c = centre.offsetBy(i, j, k);
          const double r = (openvdb::Vec3R(c.x(), c.y(), c.z()) * voxel - x).length();
          if (r >= support) continue;
          accessor.setValue(c, accessor.getValue(c) + float(volume * kernel.value(Real(r))));
        }
  }
  if (p.smoothing > 0) openvdb::tools::Filter<openvdb::FloatGrid>(*field).gaussian(1, p.smoothing);
  return field;
}

SurfaceMesh meshOf(const openvdb::FloatGrid& field) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  if (field.activeVoxelCount() > 0) openvdb::tools::volumeToMesh(field, points, triangles, quads, 0.5, 0.0);
  SurfaceMesh m;
  m.vertices.reserve(points.size());
  for (const auto& v : points) m.vertices.push_back({v.x(), v.y(), v.z()});
  for (const auto& t : triangles) m.triangles.push_back({t.x(), t.y(), t.z()});
  for (const auto& q : quads) {
    m.triangles.push_back({q.x(), q.y(), q.z()});
    m.triangles.push_back({q.x(), q.z(), q.w()});
  }
  if (m.volume() < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// The narrow-band level set of a closed mesh (what renderers want from a .vdb).
openvdb::FloatGrid::Ptr levelSetOf(const SurfaceMesh& mesh, double voxel, const std::string& name) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  const auto transform = openvdb::math::Transform::createLinearTransform(voxel);
  for (const auto& v : mesh.vertices) points.emplace_back(v[0], v[1], v[2]);  // world space, as meshToLevelSet takes them
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  openvdb::FloatGrid::Ptr grid =
      mesh.triangles.empty()
          ? openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0)
          : openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*transform, points, triangles, 3.0f);
  grid->setName(name);
  return grid;
}

// Per vertex, the sand particles' saturation within 2 dx, weighted by the
// poly6 shape (1 - r^2/R^2)^3; the nearest particle's where none is that close.
void sampleSaturation(SurfaceMesh& mesh, const std::vector<Vec3>& sand, const std::vector<float>& saturation,
                      double spacing) {
  mesh.saturation.assign(mesh.vertices.size(), 0.0f);
  if (sand.empty()) return;
  const Real radius = Real(2 * spacing);
  Vec3 lo = sand[0], hi = sand[0];
  for (const Vec3& x : sand) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  lo.array() -= 2 * radius;
  hi.array() += 2 * radius;
  UniformGrid grid;
  grid.build(sand, lo, hi - lo, radius);
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3 x(mesh.vertices[v][0], mesh.vertices[v][1], mesh.vertices[v][2]);
    double weight = 0, sum = 0, nearest = 1e30;
    float nearestValue = 0;
    grid.forEachCandidate(x, [&](std::uint32_t j, const Vec3& xj) {
      const double r2 = (x - xj).squaredNorm(), q = 1 - r2 / double(radius * radius);
      if (r2 < nearest) {
        nearest = r2;
        nearestValue = saturation[j];
      }
      if (q <= 0) return;
      weight += q * q * q;
      sum += q * q * q * saturation[j];
    });
    mesh.saturation[v] = weight > 0 ? float(sum / weight) : nearestValue;
  }
}


}  // namespace

double SurfaceMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) {
    const auto &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
         double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
         double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
  }
  return v / 6;
}

bool SurfaceMesh::isClosed() const {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  return !edges.empty() && std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
}

Surfaces buildSurfaces(const Frame& frame, const std::vector<bool>& isSand, int waterMaterial,
                       const SurfaceParams& params, const std::string& vdbPath) {
  initializeOpenVdb();
  const std::vector<float> material = frameColumn(frame, "material");
  std::vector<float> saturation = frameColumn(frame, "saturation");
  if (saturation.empty()) saturation.assign(frame.count, 0.0f);
  std::vector<openvdb::Vec3R> water, sand;
  std::vector<Vec3> sandPoints;
  std::vector<float> sandSaturation;
  for (std::size_t i = 0; i < frame.count; ++i) {
    const int m = material.empty() ? 0 : int(material[i]);
    const openvdb::Vec3R x(frame.position[3 * i], frame.position[3 * i + 1], frame.position[3 * i + 2]);
    if (m == waterMaterial) water.push_back(x);
    else if (m >= 0 && std::size_t(m) < isSand.size() && isSand[m]) {
      sand.push_back(x);
      sandPoints.emplace_back(Real(x.x()), Real(x.y()), Real(x.z()));
      sandSaturation.push_back(saturation[i]);
    }
  }
  Surfaces s;
  s.water = meshOf(*colourFieldOf(water, params));
  s.sand = meshOf(*colourFieldOf(sand, params));
  sampleSaturation(s.sand, sandPoints, sandSaturation, params.spacing);
  if (!vdbPath.empty()) {
    const double voxel = params.voxel > 0 ? params.voxel : 0.5 * params.spacing;
    openvdb::FloatGrid::Ptr waterGrid = levelSetOf(s.water, voxel, "water");
    openvdb::FloatGrid::Ptr sandGrid = levelSetOf(s.sand, voxel, "sand");
    // Written whole under a temporary name, then renamed into place.
    const std::string temporary = vdbPath + ".tmp";
    openvdb::io::File file(temporary);
    file.write(openvdb::GridPtrVec{waterGrid, sandGrid});
    file.close();
    std::error_code error;
    std::filesystem::rename(temporary, vdbPath, error);
    if (error) throw std::runtime_error(vdbPath + ": cannot write: " + error.message());
  }
  return s;
}

std::string encodeMeshPly(const SurfaceMesh& m) {
  const bool withSaturation = m.saturation.size() == m.vertices.size() && !m.vertices.empty();
  ply::ElementToWrite vertex{"vertex", m.vertices.size(), {}, nullptr};
  static_assert(sizeof(m.vertices[0]) == 3 * sizeof(float));
  const float* xyz = reinterpret_cast<const float*>(m.vertices.data());
  vertex.columns = {ply::column("x", ply::Type::Float32, xyz, 0, 3), ply::column("y", ply::Type::Float32, xyz, 1, 3),
                    ply::column("z", ply::Type::Float32, xyz, 2, 3)};
  std::vector<std::array<std::uint8_t, 3>> rgb;
  if (withSaturation) {
    for (float s : m.saturation) {
      const std::array<float, 3> c = sandColour(s);
      rgb.push_back({std::uint8_t(255 * c[0] + 0.5f), std::uint8_t(255 * c[1] + 0.5f), std::uint8_t(255 * c[2] + 0.5f)});
    }
    vertex.columns.push_back(ply::column("saturation", ply::Type::Float32, m.saturation.data()));
    const char* names[3] = {"red", "green", "blue"};
    const std::uint8_t* bytes = reinterpret_cast<const std::uint8_t*>(rgb.data());
    for (int c = 0; c < 3; ++c) vertex.columns.push_back(ply::column(names[c], ply::Type::UInt8, bytes, c, 3));
  }
  const ply::ElementToWrite face{"face", m.triangles.size(), {}, &m.triangles};
  return ply::encode({"silt surface"}, {vertex, face});
}

std::string encodeMeshObj(const SurfaceMesh& m) {
  const bool withSaturation = m.saturation.size() == m.vertices.size() && !m.vertices.empty();
  std::string out = "# silt surface\n";
  char line[160];
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    const auto& x = m.vertices[v];
    if (withSaturation) {
      const std::array<float, 3> c = sandColour(m.saturation[v]);
      std::snprintf(line, sizeof line, "v %.7g %.7g %.7g %.4f %.4f %.4f\n", x[0], x[1], x[2], c[0], c[1], c[2]);
    } else {
      std::snprintf(line, sizeof line, "v %.7g %.7g %.7g\n", x[0], x[1], x[2]);
    }
    out += line;
  }
  for (const auto& t : m.triangles) {
    std::snprintf(line, sizeof line, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += line;
  }
  return out;
}

}  // namespace silt

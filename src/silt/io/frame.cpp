#include "silt/io/frame.h"

#include "silt/core/ply.h"

#include "silt/io/binary.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>

namespace silt {

std::vector<std::string> gatheredColumnNames(const std::string& attribute) {
  for (const GatheredColumns& g : kGatheredColumns)
    if (attribute == g.attribute) return std::vector<std::string>(g.columns, g.columns + g.components);
  return {};
}

Frame collectFrame(const World& world, int index) {
  const ParticleStore& ps = world.particles;
  const std::size_t n = ps.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ps.id[a] < ps.id[b]; });

  Frame f;
  f.time = world.time;
  f.index = index;
  f.count = n;
  f.position.resize(3 * n);
  FrameAttribute velocity{"velocity", 3, FrameAttribute::Type::Float32, std::vector<float>(3 * n), {}};
  FrameAttribute id{"id", 1, FrameAttribute::Type::Int32, {}, std::vector<std::int32_t>(n)};
  FrameAttribute material{"material", 1, FrameAttribute::Type::Int32, {}, std::vector<std::int32_t>(n)};
  FrameAttribute density{"density", 1, FrameAttribute::Type::Float32, std::vector<float>(n), {}};
  FrameAttribute pressure{"pressure", 1, FrameAttribute::Type::Float32, std::vector<float>(n), {}};
  FrameAttribute rigid{"rigid", 1, FrameAttribute::Type::Int32, {}, std::vector<std::int32_t>(n)};
  FrameAttribute cluster{"cluster", 1, FrameAttribute::Type::Int32, {}, std::vector<std::int32_t>(n)};
  FrameAttribute saturation{"saturation", 1, FrameAttribute::Type::Float32, std::vector<float>(n), {}};
  FrameAttribute storedWater{"storedWater", 1, FrameAttribute::Type::Float32, std::vector<float>(n), {}};
  FrameAttribute cohesion{"cohesion", 1, FrameAttribute::Type::Float32, std::vector<float>(n), {}};
  FrameAttribute porePressure{"porePressure", 1, FrameAttribute::Type::Float32, std::vector<float>(n), {}};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    for (int a = 0; a < 3; ++a) {
      f.position[3 * k + a] = float(ps.position[i][a]);
      velocity.floats[3 * k + a] = float(ps.velocity[i][a]);
    }
    id.ints[k] = std::int32_t(ps.id[i]);
    material.ints[k] = std::int32_t(ps.material[i]);
    density.floats[k] = float(ps.density[i]);
    pressure.floats[k] = float(ps.pressure[i]);
    rigid.ints[k] = ps.rigid[i];
    cluster.ints[k] = ps.cluster[i];
    saturation.floats[k] = float(ps.saturation[i]);
    storedWater.floats[k] = float(ps.storedWater[i]);
    cohesion.floats[k] = float(ps.cohesion[i] / std::sqrt(Real(3)));  // the Mohr-Coulomb c, Pa
    porePressure.floats[k] = float(ps.porePressure[i]);
  }
  f.attributes = {std::move(velocity), std::move(id),    std::move(material), std::move(density),
                  std::move(pressure), std::move(rigid), std::move(cluster), std::move(saturation),
                  std::move(storedWater), std::move(cohesion), std::move(porePressure)};
  if (world.plasticSand) {
    FrameAttribute stress{"granularStress", 6, FrameAttribute::Type::Float32, std::vector<float>(6 * n), {}};
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < 6; ++c)
        stress.floats[6 * k + c] =
            float(ps.granularStress[order[k]](kSymmetricTensorRow[c], kSymmetricTensorColumn[c]));
    f.attributes.push_back(std::move(stress));
  }
  return f;
}

std::string encodePly(const Frame& f) {
  std::ostringstream comment;
  comment << "silt frame " << f.index << " time " << f.time;
  ply::ElementToWrite vertex{"vertex", f.count, {}, nullptr};
  const char* axes[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) vertex.columns.push_back(ply::column(axes[c], ply::Type::Float32, f.position.data(), c, 3));
  for (const auto& a : f.attributes) {
    const bool isFloat = a.type == FrameAttribute::Type::Float32;
    const std::vector<std::string> columns = gatheredColumnNames(a.name);
    for (int c = 0; c < a.components; ++c) {
      const std::string name = !columns.empty() ? columns[c]
                               : a.components == 1 ? a.name
                                                   : a.name + "_" + std::to_string(c);
      vertex.columns.push_back(isFloat ? ply::column(name, ply::Type::Float32, a.floats.data(), c, a.components)
                                       : ply::column(name, ply::Type::Int32, a.ints.data(), c, a.components));
    }
  }
  return ply::encode({comment.str()}, {vertex});
}

std::string encodeVtu(const Frame& f) {
  // Appended blocks: each is a UInt64 byte count, then the raw values.
  std::string data;
  std::vector<std::uint64_t> offsets;
  auto block = [&](const void* values, std::uint64_t bytes) {
    offsets.push_back(data.size());
    appendRaw(data, bytes);
    data.append(static_cast<const char*>(values), bytes);
  };
  const std::uint64_t n = f.count;
  block(f.position.data(), 12 * n);
  for (const auto& a : f.attributes)
    block(a.type == FrameAttribute::Type::Float32 ? static_cast<const void*>(a.floats.data())
                                                  : static_cast<const void*>(a.ints.data()),
          4 * n * a.components);
  std::vector<std::int64_t> connectivity(n), cellOffsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::uint64_t k = 0; k < n; ++k) {
    connectivity[k] = std::int64_t(k);
    cellOffsets[k] = std::int64_t(k + 1);
  }
  block(connectivity.data(), 8 * n);
  block(cellOffsets.data(), 8 * n);
  block(types.data(), n);

  std::ostringstream x;
  std::size_t b = 0;
  x << "<?xml version=\"1.0\"?>\n<!-- silt frame " << f.index << " time " << f.time << " -->\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "  <UnstructuredGrid>\n    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" "
       "NumberOfTuples=\"1\" format=\"ascii\">"
    << f.time << "</DataArray>\n    </FieldData>\n"
    << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
    << "      <Points>\n        <DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"appended\" offset=\""
    << offsets[b++] << "\"/>\n      </Points>\n      <PointData>\n";
  for (const auto& a : f.attributes)
    x << "        <DataArray type=\"" << (a.type == FrameAttribute::Type::Float32 ? "Float32" : "Int32")
      << "\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components << "\" format=\"appended\" offset=\""
      << offsets[b++] << "\"/>\n";
  x << "      </PointData>\n      <Cells>\n"
    << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"" << offsets[b]
    << "\"/>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"" << offsets[b + 1]
    << "\"/>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" << offsets[b + 2]
    << "\"/>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = x.str();
  out += data;
  out += "\n  </AppendedData>\n</VTKFile>\n";
  return out;
}

std::string encodePvd(const std::vector<std::pair<double, std::string>>& frames) {
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (const auto& [time, file] : frames)
    x << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
  x << "  </Collection>\n</VTKFile>\n";
  return x.str();
}

}  // namespace silt

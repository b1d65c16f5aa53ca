#include "silt/io/frame_reader.h"

#include "silt/core/ply.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace silt {
namespace {
// The gathered attribute (frame.h) a PLY column belongs to, and its component
// there; nullptr for a column of its own.
const GatheredColumns* gatheredAttributeOf(const std::string& column, int& component) {
  for (const GatheredColumns& g : kGatheredColumns)
    for (int c = 0; c < g.components; ++c)
      if (column == g.columns[c]) {
        component = c;
        return &g;
      }
  return nullptr;
}
}  // namespace

Frame decodePly(const std::string& bytes, const std::string& path) {
  auto fail = [&](const std::string& why) -> FrameReadError {
    return FrameReadError(path + ": not a silt frame: " + why);
  };
  ply::File file;
  try {
    file = ply::decode(bytes, path);
  } catch (const ply::Error& e) {
    const std::string what = e.what();
    throw fail(what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what);
  }
  if (file.format != "binary_little_endian") throw fail("expected format binary_little_endian");
  if (file.elements.size() != 1 || file.elements[0].name != "vertex") throw fail("expected one element, vertex");
  const ply::Element& vertex = file.elements[0];
  const auto& properties = vertex.properties;
  for (const auto& p : properties)
    if (p.isList || (p.type != ply::Type::Float32 && p.type != ply::Type::Int32))
      throw fail("property " + p.name + " of type " + (p.isList ? "list" : ply::nameOf(p.type)));
  if (properties.size() < 3 || properties[0].name != "x" || properties[1].name != "y" || properties[2].name != "z")
    throw fail("expected x y z first");
  // Nothing after the rows either: a frame is exactly its header and its rows.
  const std::size_t expected = bytes.find("end_header\n") + std::strlen("end_header\n") + 4 * properties.size() * vertex.count;
  if (bytes.size() != expected)
    throw fail("the file is " + std::to_string(bytes.size()) + " bytes; its header says " + std::to_string(expected));
  Frame f;
  for (const auto& c : file.comments) {
    std::istringstream words(c);
    std::string silt, word;
    words >> silt >> word;
    if (silt == "silt" && word == "frame") words >> f.index >> word >> f.time;
  }
  f.count = vertex.count;
  f.position.resize(3 * f.count);
  for (int a = 0; a < 3; ++a)
    for (std::size_t k = 0; k < f.count; ++k) f.position[3 * k + a] = float(properties[a].values[k]);
  // Columns: velocity gathers vx vy vz, granularStress its six (kGatheredColumns);
  // every other property is its own column.
  for (std::size_t p = 3; p < properties.size(); ++p) {
    const std::string& name = properties[p].name;
    const std::vector<double>& values = properties[p].values;
    int component = 0;
    if (const GatheredColumns* gathered = gatheredAttributeOf(name, component)) {
      auto it = std::find_if(f.attributes.begin(), f.attributes.end(),
                             [&](const auto& a) { return a.name == gathered->attribute; });
      if (it == f.attributes.end()) {
        f.attributes.push_back({gathered->attribute, gathered->components, FrameAttribute::Type::Float32,
                                std::vector<float>(std::size_t(gathered->components) * f.count), {}});
        it = f.attributes.end() - 1;
      }
      for (std::size_t k = 0; k < f.count; ++k) it->floats[gathered->components * k + component] = float(values[k]);
    } else if (properties[p].type == ply::Type::Float32) {
      f.attributes.push_back({name, 1, FrameAttribute::Type::Float32, std::vector<float>(values.begin(), values.end()), {}});
    } else {
      FrameAttribute a{name, 1, FrameAttribute::Type::Int32, {}, std::vector<std::int32_t>(f.count)};
      for (std::size_t k = 0; k < f.count; ++k) a.ints[k] = std::int32_t(values[k]);
      f.attributes.push_back(std::move(a));
    }
  }
  return f;
}

Frame readPlyFrame(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FrameReadError(path + ": cannot open");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return decodePly(bytes.str(), path);
}

std::vector<float> frameColumn(const Frame& frame, const std::string& name) {
  for (const auto& a : frame.attributes) {
    if (a.name != name || a.components != 1) continue;
    if (a.type == FrameAttribute::Type::Float32) return a.floats;
    return std::vector<float>(a.ints.begin(), a.ints.end());
  }
  return {};
}

std::vector<std::pair<int, std::string>> listPlyFrames(const std::string& runDir) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(runDir, error)) throw FrameReadError(runDir + ": not a folder");
  const std::regex name("particles_([0-9]{6})\\.ply");
  std::vector<std::pair<int, std::string>> frames;
  for (const auto& entry : fs::directory_iterator(runDir)) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (std::regex_match(file, m, name)) frames.emplace_back(std::stoi(m[1]), entry.path().string());
  }
  std::sort(frames.begin(), frames.end());
  if (frames.empty())
    throw FrameReadError(runDir + ": no particles_NNNNNN.ply frames (run with \"output\": {\"formats\": [\"ply\"]})");
  return frames;
}

}  // namespace silt

#include "silt/io/frame_reader.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace silt {

Frame decodePly(const std::string& bytes, const std::string& path) {
  auto fail = [&](const std::string& why) -> FrameReadError {
    return FrameReadError(path + ": not a silt frame: " + why);
  };
  const std::size_t end = bytes.find("end_header\n");
  if (bytes.rfind("ply\n", 0) != 0 || end == std::string::npos) throw fail("no PLY header");
  std::istringstream header(bytes.substr(0, end));
  Frame f;
  struct Property {
    std::string name;
    bool isFloat;
  };
  std::vector<Property> properties;
  bool binary = false, sawVertex = false;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "format") {
      std::string format;
      words >> format;
      binary = format == "binary_little_endian";
    } else if (first == "comment") {
      std::string silt, word;
      words >> silt >> word;
      if (silt == "silt" && word == "frame") words >> f.index >> word >> f.time;
    } else if (first == "element") {
      std::string name;
      words >> name >> f.count;
      if (name != "vertex" || sawVertex) throw fail("expected one element, vertex");
      sawVertex = true;
    } else if (first == "property") {
      std::string type, name;
      words >> type >> name;
      if (type != "float" && type != "int") throw fail("property " + name + " of type " + type);
      properties.push_back({name, type == "float"});
    }
  }
  if (!binary) throw fail("expected format binary_little_endian");
  if (properties.size() < 3 || properties[0].name != "x" || properties[1].name != "y" || properties[2].name != "z")
    throw fail("expected x y z first");
  const std::size_t row = 4 * properties.size(), start = end + std::strlen("end_header\n");
  if (f.count > (bytes.size() - start) / std::max<std::size_t>(row, 1) || bytes.size() - start != row * f.count)
    throw fail("the file is " + std::to_string(bytes.size()) + " bytes; its header says " +
               std::to_string(start + row * f.count));
  f.position.resize(3 * f.count);
  // Columns: velocity gathers vx vy vz; every other property is its own column.
  std::vector<std::pair<int, int>> target(properties.size(), {-1, 0});  // attribute, component
  for (std::size_t p = 3; p < properties.size(); ++p) {
    const std::string& name = properties[p].name;
    if (name == "vx" || name == "vy" || name == "vz") {
      auto it = std::find_if(f.attributes.begin(), f.attributes.end(), [](const auto& a) { return a.name == "velocity"; });
      if (it == f.attributes.end()) {
        f.attributes.push_back({"velocity", 3, FrameAttribute::Type::Float32, std::vector<float>(3 * f.count), {}});
        it = f.attributes.end() - 1;
      }
      target[p] = {int(it - f.attributes.begin()), name[1] - 'x'};
    } else {
      FrameAttribute a{name, 1, properties[p].isFloat ? FrameAttribute::Type::Float32 : FrameAttribute::Type::Int32, {}, {}};
      if (properties[p].isFloat) a.floats.resize(f.count); else a.ints.resize(f.count);
      f.attributes.push_back(std::move(a));
      target[p] = {int(f.attributes.size() - 1), 0};
    }
  }
  const char* data = bytes.data() + start;
  for (std::size_t k = 0; k < f.count; ++k)
    for (std::size_t p = 0; p < properties.size(); ++p, data += 4) {
      if (p < 3) {
        std::memcpy(&f.position[3 * k + p], data, 4);
        continue;
      }
      FrameAttribute& a = f.attributes[target[p].first];
      if (a.type == FrameAttribute::Type::Float32) std::memcpy(&a.floats[a.components * k + target[p].second], data, 4);
      else std::memcpy(&a.ints[k], data, 4);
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

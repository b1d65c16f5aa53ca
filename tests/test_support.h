#pragma once
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "silt/scene/scene_parser.h"
#include "silt/sim/run.h"
#include "silt/sim/world.h"

namespace silt::test {

// A measured figure for RecordProperty, in six significant digits (std::to_string
// prints six decimals, so a kinetic energy of 3e-7 J reads 0.000000).
inline std::string figure(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

inline std::string sourcePath(const std::string& relative) { return std::string(SILT_SOURCE_DIR) + "/" + relative; }

// SILT_TEST_SET="path=value;path=value" is applied before each test's own
// overrides, so that the scene-based validation tests can be run with other
// settings, e.g. "simulation.pressureSolver=dfsph;simulation.viscositySolver=implicit"
// (docs/validation.md, "With DFSPH").
inline std::vector<std::string> environmentOverrides() {
  std::vector<std::string> out;
  const char* text = std::getenv("SILT_TEST_SET");
  if (!text) return out;
  std::stringstream parts(text);
  std::string part;
  while (std::getline(parts, part, ';'))
    if (!part.empty()) out.push_back(part);
  return out;
}

// Loads a shipped scene with overrides and builds it, as `silt run` does.
inline World loadWorld(const std::string& scene, const std::vector<std::string>& overrides = {}) {
  std::vector<std::string> all = environmentOverrides();
  all.insert(all.end(), overrides.begin(), overrides.end());
  return buildWorld(loadScene(sourcePath(scene), all));
}

// A column's top against the end wall at x = 0: the highest particle within
// half a column length (xMax) of the wall, so that the runout is not counted.
inline double columnTop(const World& w, double xMax = 0.025) {
  double y = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (w.particles.position[i][0] < xMax) y = std::max(y, double(w.particles.position[i][1]));
  return y;
}

inline std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An empty scratch folder (not yet created) under the temporary directory.
inline std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("silt_test_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

struct CommandResult {
  int exitCode;
  std::string output;
};

// Runs the silt binary with these arguments; stdout and stderr together.
inline CommandResult runSilt(const std::string& arguments) {
  const std::string command = std::string(SILT_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

}  // namespace silt::test

#pragma once
#include <string>
#include <vector>

#include "silt/scene/scene_parser.h"
#include "silt/sim/run.h"
#include "silt/sim/world.h"

namespace silt::test {

inline std::string sourcePath(const std::string& relative) { return std::string(SILT_SOURCE_DIR) + "/" + relative; }

// Loads a shipped scene with overrides and builds it, as `silt run` does.
inline World loadWorld(const std::string& scene, const std::vector<std::string>& overrides = {}) {
  return buildWorld(loadScene(sourcePath(scene), overrides));
}

}  // namespace silt::test

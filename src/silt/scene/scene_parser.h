#pragma once
// Scene files: parse, apply --set overrides, validate into a Scene.
#include <stdexcept>
#include <string>
#include <vector>

#include "silt/scene/scene.h"

namespace silt {

// A problem in a scene file: names the file, the JSON path, what was found
// and what is allowed. The command line exits with code 2 on it.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads and validates a scene file. overrides are "path=value" strings
// (path with dots, value as JSON or a bare string) applied before validation.
Scene loadScene(const std::string& file, const std::vector<std::string>& overrides = {});

// The resolved scene of a run (its run.json, key "scene"), for --resume.
// overrides apply as for loadScene (e.g. a later simulation.endTime).
Scene loadRunScene(const std::string& runJson, const std::vector<std::string>& overrides = {});

// Validates an already parsed document; file is used in messages and to
// resolve relative mesh paths.
Scene parseScene(const OrderedJson& document, const std::string& file);

// Applies one "path=value" override to a document.
void applyOverride(OrderedJson& document, const std::string& assignment, const std::string& file);

}  // namespace silt

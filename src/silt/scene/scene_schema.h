#pragma once
// The scene schema: for each key of a flat scene section, its type, unit,
// default, range and one line of doc. One table drives the parser
// (scene_parser.cpp), the defaults (a default-constructed section), run.json
// (sceneToJson) and the key tables of docs/scene-format.md (`silt keys`
// prints them; the SceneSchema tests fail when the docs disagree).
#include <string>
#include <variant>
#include <vector>

#include "silt/scene/scene.h"

namespace silt {

template <class Section>
using KeyField = std::variant<double Section::*, int Section::*, bool Section::*, std::string Section::*,
                              Vec3d Section::*, std::vector<std::string> Section::*>;

template <class Section>
struct KeySpec {
  const char* key;
  const char* unit;  // "–" when the value has none
  KeyField<Section> field;
  double lo = 0, hi = 0;  // numbers and integers: the accepted closed range
  const char* range = "";  // the range as the docs and the error messages write it
  std::vector<std::string> allowed = {};  // strings and lists of strings: the accepted values
  const char* doc = "";
  const char* defaultText = nullptr;  // the docs' default where the value alone would mislead ("0 = auto")
  bool sandOnly = false;              // materials: read only for "type": "sand"
  bool required = false;
  bool scalar = false;  // [x,y,z] keys: a single number stands for [x, x, x]
};

const std::vector<KeySpec<SimulationSpec>>& simulationKeys();
const std::vector<KeySpec<MaterialSpec>>& materialKeys();
const std::vector<KeySpec<BoundarySpec>>& boundaryKeys();  // the keys besides the shape
const std::vector<KeySpec<BoxSpec>>& boxKeys();            // "box": {...}, also the domain and a rain box
const std::vector<KeySpec<ShapeSpec>>& sphereKeys();       // "sphere": {...}
const std::vector<KeySpec<ShapeSpec>>& planeKeys();        // "plane": {...}, boundaries only
const std::vector<KeySpec<Transform>>& meshKeys();         // beside "mesh": "file": the transform
const std::vector<KeySpec<BodySpec>>& bodyKeys();          // the keys besides the material and the shape
const std::vector<KeySpec<EmitterSpec>>& jetKeys();        // "type": "jet", besides the material
const std::vector<KeySpec<EmitterSpec>>& rainKeys();       // "type": "rain", besides the material and its box
const std::vector<KeySpec<OutputSpec>>& outputKeys();
const std::vector<KeySpec<CameraSpec>>& cameraKeys();

// "0.001", "[0, -9.81, 0]", "\"wcsph\"": a value as the docs write it.
std::string formatKeyValue(double value);

// The docs' key table of a section: the header and one row per key.
template <class Section>
std::string markdownKeyTable(const std::vector<KeySpec<Section>>& keys);

// The section's keys as run.json writes them (sandOnly keys only if sand).
template <class Section>
OrderedJson keysToJson(const std::vector<KeySpec<Section>>& keys, const Section& section, bool sand = true);

}  // namespace silt

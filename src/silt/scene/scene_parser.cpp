#include "silt/scene/scene_parser.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <variant>

#include "silt/scene/scene_schema.h"

namespace silt {
namespace {

namespace fs = std::filesystem;

std::string describe(const OrderedJson& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& found,
                       const std::string& expected) {
  throw SceneError(file + ": " + (path.empty() ? "(top level)" : path) + ": found " + found + "; expected " +
                   expected);
}

// One JSON object being read: remembers which keys were asked for, so that
// any other key is reported as unknown, with the list of allowed ones.
class ObjectReader {
 public:
  ObjectReader(const OrderedJson& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node_.is_object()) fail(file_, path_, describe(node_), "a JSON object { ... }");
  }

  std::string pathOf(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool has(const std::string& key) {
    known_.insert(key);
    return node_.contains(key);
  }
  const OrderedJson& raw(const std::string& key) {
    known_.insert(key);
    return node_.at(key);
  }

  double number(const std::string& key, double fallback, double lo, double hi, const char* range) {
    if (!has(key)) return fallback;
    return checkedNumber(raw(key), pathOf(key), lo, hi, range);
  }
  double requiredNumber(const std::string& key, double lo, double hi, const char* range) {
    if (!has(key)) fail(file_, pathOf(key), "nothing", std::string("a number ") + range);
    return checkedNumber(raw(key), pathOf(key), lo, hi, range);
  }
  double checkedNumber(const OrderedJson& v, const std::string& path, double lo, double hi, const char* range) {
    if (!v.is_number()) fail(file_, path, describe(v), std::string("a number ") + range);
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) fail(file_, path, describe(v), std::string("a number ") + range);
    return x;
  }
  int integer(const std::string& key, int fallback, int lo, int hi, const char* range) {
    if (!has(key)) return fallback;
    const OrderedJson& v = raw(key);
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
      fail(file_, pathOf(key), describe(v), std::string("an integer ") + range);
    return v.get<int>();
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const OrderedJson& v = raw(key);
    if (!v.is_boolean()) fail(file_, pathOf(key), describe(v), "true or false");
    return v.get<bool>();
  }
  std::string string(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
    if (!has(key)) return fallback;
    return checkedString(raw(key), pathOf(key), allowed);
  }
  std::string checkedString(const OrderedJson& v, const std::string& path, const std::vector<std::string>& allowed) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    const std::string expected = allowed.empty() ? "a string" : "one of " + list;
    if (!v.is_string()) fail(file_, path, describe(v), expected);
    const std::string s = v.get<std::string>();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end())
      fail(file_, path, describe(v), expected);
    return s;
  }
  Vec3d vec3(const std::string& key, const Vec3d& fallback, bool required = false) {
    if (!has(key)) {
      if (required) fail(file_, pathOf(key), "nothing", "an array of 3 numbers [x, y, z]");
      return fallback;
    }
    const OrderedJson& v = raw(key);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      fail(file_, pathOf(key), describe(v), "an array of 3 numbers [x, y, z]");
    Vec3d out(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (!out.allFinite()) fail(file_, pathOf(key), describe(v), "finite numbers");
    return out;
  }
  ObjectReader object(const std::string& key) { return ObjectReader(raw(key), pathOf(key), file_); }

  // Reports the first key that nobody asked for.
  void rejectUnknownKeys() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (known_.count(it.key())) continue;
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      fail(file_, pathOf(it.key()), "an unknown key \"" + it.key() + "\"", "one of the keys: " + list);
    }
  }

 private:
  const OrderedJson& node_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> known_;
};


// "in [1e-5, 10] (m)", ">= 0 (s)": what an error message says a key allows.
template <class Section>
std::string allowedText(const KeySpec<Section>& k) {
  std::string range = k.range;
  const std::string atLeast = "≥ ";
  if (range.rfind(atLeast, 0) == 0) range = ">= " + range.substr(atLeast.size());
  else range = "in " + range;
  if (std::string(k.unit) != "–") range += std::string(" (") + k.unit + ")";
  return range;
}

// Reads every key of a flat section through its schema (scene_schema.h):
// each absent key keeps the section's default.
template <class Section>
void readKeys(ObjectReader& r, const std::vector<KeySpec<Section>>& keys, Section& section, bool sand = true) {
  for (const auto& k : keys) {
    if (k.sandOnly && !sand) continue;
    std::visit(
        [&](auto member) {
          auto& value = section.*member;
          using T = std::decay_t<decltype(value)>;
          const std::string allowed = allowedText(k);
          if constexpr (std::is_same_v<T, double>)
            value = k.required ? r.requiredNumber(k.key, k.lo, k.hi, allowed.c_str())
                               : r.number(k.key, value, k.lo, k.hi, allowed.c_str());
          else if constexpr (std::is_same_v<T, int>)
            value = r.integer(k.key, value, int(k.lo), int(k.hi), allowed.c_str());
          else if constexpr (std::is_same_v<T, bool>)
            value = r.boolean(k.key, value);
          else if constexpr (std::is_same_v<T, std::string>)
            value = r.string(k.key, value, k.allowed);
          else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
            if (!r.has(k.key)) return;
            const OrderedJson& list = r.raw(k.key);
            std::string names;
            for (const auto& a : k.allowed) names += (names.empty() ? "" : ", ") + ("\"" + a + "\"");
            value.clear();
            if (list.is_string()) {  // one name is a list of one
              value.push_back(r.checkedString(list, r.pathOf(k.key), k.allowed));
              return;
            }
            if (!list.is_array()) fail(r.file(), r.pathOf(k.key), describe(list), "one of " + names + ", or an array of them");
            for (const auto& item : list) value.push_back(r.checkedString(item, r.pathOf(k.key), k.allowed));
          } else {
            if (k.scalar && r.has(k.key) && r.raw(k.key).is_number()) {
              const double x = r.checkedNumber(r.raw(k.key), r.pathOf(k.key), k.lo, k.hi, allowed.c_str());
              value = Vec3d(x, x, x);
              return;
            }
            value = r.vec3(k.key, value, k.required);
            if (k.lo < k.hi && r.has(k.key) && ((value.array() < k.lo).any() || (value.array() > k.hi).any()))
              fail(r.file(), r.pathOf(k.key), describe(r.raw(k.key)),
                   std::string("an array of 3 numbers, each ") + allowed + (k.scalar ? ", or one such number" : ""));
          }
        },
        k.field);
  }
}

std::string resolveMeshPath(const std::string& sceneFile, const std::string& meshFile, const std::string& path) {
  const fs::path given(meshFile);
  std::vector<fs::path> tried;
  if (given.is_absolute()) {
    tried.push_back(given);
  } else {
    tried.push_back(fs::path(sceneFile).parent_path() / given);
    tried.push_back(fs::current_path() / given);
  }
  for (const auto& p : tried)
    // The error_code form: a name the file system rejects (too long, ...) is just "not found".
    if (std::error_code error; fs::is_regular_file(p, error)) return fs::absolute(p).lexically_normal().string();
  std::string list;
  for (const auto& p : tried) list += (list.empty() ? "" : " or ") + p.lexically_normal().string();
  fail(sceneFile, path, "\"" + meshFile + "\", which does not exist",
       "an existing .obj or .ply file (looked for " + list + ")");
}

void readBox(ObjectReader& parent, const std::string& key, Vec3d& lo, Vec3d& hi) {
  ObjectReader box = parent.object(key);
  BoxSpec spec{lo, hi};
  readKeys(box, boxKeys(), spec);
  if ((spec.max.array() <= spec.min.array()).any())
    fail(box.file(), box.pathOf("max"), describe(parent.raw(key)["max"]), "max > min on every axis");
  box.rejectUnknownKeys();
  lo = spec.min;
  hi = spec.max;
}

// A shape is given by exactly one of the keys "box", "sphere", "mesh" (and "plane" where allowed).
ShapeSpec readShape(ObjectReader& r, bool allowPlane) {
  ShapeSpec shape;
  std::vector<std::string> present;
  for (const char* k : {"box", "sphere", "mesh", "plane"})
    if (r.has(k) && (allowPlane || std::string(k) != "plane")) present.push_back(k);
  const std::string choices = allowPlane ? "exactly one of \"box\", \"sphere\", \"mesh\", \"plane\""
                                         : "exactly one of \"box\", \"sphere\", \"mesh\"";
  if (present.size() != 1)
    fail(r.file(), r.path(), present.empty() ? "no shape" : std::to_string(present.size()) + " shapes", choices);
  const std::string& kind = present[0];
  if (kind == "box") {
    shape.kind = ShapeSpec::Kind::Box;
    readBox(r, "box", shape.min, shape.max);
  } else if (kind == "sphere") {
    shape.kind = ShapeSpec::Kind::Sphere;
    ObjectReader s = r.object("sphere");
    readKeys(s, sphereKeys(), shape);
    s.rejectUnknownKeys();
  } else if (kind == "plane") {
    shape.kind = ShapeSpec::Kind::Plane;
    ObjectReader p = r.object("plane");
    readKeys(p, planeKeys(), shape);
    if (shape.normal.norm() < 1e-12) fail(p.file(), p.pathOf("normal"), "a zero vector", "a non-zero normal");
    shape.normal.normalize();
    p.rejectUnknownKeys();
  } else {
    shape.kind = ShapeSpec::Kind::Mesh;
    shape.meshFile = r.checkedString(r.raw("mesh"), r.pathOf("mesh"), {});
    const std::string ext = fs::path(shape.meshFile).extension().string();
    if (ext != ".obj" && ext != ".ply" && ext != ".OBJ" && ext != ".PLY")
      fail(r.file(), r.pathOf("mesh"), describe(r.raw("mesh")), "a path ending in .obj or .ply");
    shape.meshPath = resolveMeshPath(r.file(), shape.meshFile, r.pathOf("mesh"));
    readKeys(r, meshKeys(), shape.transform);
  }
  return shape;
}

MaterialIndex readMaterialName(ObjectReader& r, const std::vector<MaterialSpec>& materials) {
  std::string list;
  for (const auto& m : materials) list += (list.empty() ? "" : ", ") + ("\"" + m.name + "\"");
  if (!r.has("material")) fail(r.file(), r.pathOf("material"), "nothing", "a material name: one of " + list);
  const OrderedJson& v = r.raw("material");
  if (v.is_string())
    for (std::size_t k = 0; k < materials.size(); ++k)
      if (materials[k].name == v.get<std::string>()) return MaterialIndex(k);
  fail(r.file(), r.pathOf("material"), describe(v), "a material name: one of " + list);
}

}  // namespace

Scene parseScene(const OrderedJson& document, const std::string& file) {
  Scene scene;
  scene.file = file;
  ObjectReader top(document, "", file);

  if (top.has("simulation")) {
    ObjectReader s = top.object("simulation");
    SimulationSpec& sim = scene.simulation;
    readKeys(s, simulationKeys(), sim);
    if (sim.minTimeStep > sim.maxTimeStep)
      fail(file, s.pathOf("minTimeStep"), std::to_string(sim.minTimeStep), "a value <= simulation.maxTimeStep");
    s.rejectUnknownKeys();
  }

  if (!top.has("domain")) fail(file, "domain", "nothing", "an object { \"min\": [x,y,z], \"max\": [x,y,z] }");
  {
    readBox(top, "domain", scene.domainMin, scene.domainMax);
  }

  if (!top.has("materials")) fail(file, "materials", "nothing", "an object of named materials");
  {
    ObjectReader m = top.object("materials");
    const OrderedJson& node = top.raw("materials");
    if (node.empty()) fail(file, "materials", "{}", "at least one material");
    for (auto it = node.begin(); it != node.end(); ++it) {
      ObjectReader mr = m.object(it.key());
      MaterialSpec spec;
      spec.name = it.key();
      spec.type = mr.string("type", spec.type, {"fluid", "sand"});
      const bool sand = spec.type == "sand";
      if (sand) spec.viscosity = 0;  // a sand's own viscosity; its mud viscosity comes with water
      if (mr.has("absorptionRate") && mr.has("absorptionSpeed"))
        fail(file, mr.pathOf("absorptionSpeed"), "both absorptionRate and absorptionSpeed",
             "one of them: absorptionSpeed (m/s) sets absorptionRate to absorptionSpeed / particleSpacing");
      readKeys(mr, materialKeys(), spec, sand);
      if (!sand) spec.clusterRange = 0;
      mr.rejectUnknownKeys();
      // One granular stage runs over all the sand, so its materials share a model.
      for (const MaterialSpec& other : scene.materials)
        if (sand && other.type == "sand" && other.granularModel != spec.granularModel)
          fail(file, mr.pathOf("granularModel"), "\"" + spec.granularModel + "\"",
               "the granularModel of sand material \"" + other.name + "\", \"" + other.granularModel +
                   "\": all sand materials of a scene use one model");
      scene.materials.push_back(spec);
    }
  }

  if (top.has("bodies")) {
    const OrderedJson& list = top.raw("bodies");
    if (!list.is_array()) fail(file, "bodies", describe(list), "an array of bodies");
    for (std::size_t k = 0; k < list.size(); ++k) {
      ObjectReader b(list[k], "bodies[" + std::to_string(k) + "]", file);
      BodySpec body;
      body.material = readMaterialName(b, scene.materials);
      body.shape = readShape(b, false);
      const bool sand = scene.materials[body.material].type == "sand";
      if (b.has("saturation") && !sand)
        fail(file, b.pathOf("saturation"), describe(b.raw("saturation")), "a saturation only on a sand body");
      readKeys(b, bodyKeys(), body, sand);
      b.rejectUnknownKeys();
      scene.bodies.push_back(body);
    }
  }

  if (top.has("emitters")) {
    const OrderedJson& list = top.raw("emitters");
    if (!list.is_array()) fail(file, "emitters", describe(list), "an array of emitters");
    for (std::size_t k = 0; k < list.size(); ++k) {
      ObjectReader e(list[k], "emitters[" + std::to_string(k) + "]", file);
      EmitterSpec em;
      em.material = readMaterialName(e, scene.materials);
      if (!e.has("type")) fail(file, e.pathOf("type"), "nothing", "one of \"jet\", \"rain\"");
      const std::string type = e.string("type", "jet", {"jet", "rain"});
      em.end = scene.simulation.endTime;  // the default of "end"
      if (type == "jet") {
        em.kind = EmitterSpec::Kind::Jet;
        readKeys(e, jetKeys(), em);
        if (em.direction.norm() < 1e-12) fail(file, e.pathOf("direction"), "a zero vector", "a non-zero direction");
        em.direction.normalize();
      } else {
        em.kind = EmitterSpec::Kind::Rain;
        readBox(e, "box", em.boxMin, em.boxMax);
        readKeys(e, rainKeys(), em);
      }
      if (em.end < em.start) fail(file, e.pathOf("end"), std::to_string(em.end), "end >= start");
      e.rejectUnknownKeys();
      scene.emitters.push_back(em);
    }
  }

  if (top.has("boundaries")) {
    const OrderedJson& list = top.raw("boundaries");
    if (!list.is_array()) fail(file, "boundaries", describe(list), "an array of boundaries");
    for (std::size_t k = 0; k < list.size(); ++k) {
      ObjectReader b(list[k], "boundaries[" + std::to_string(k) + "]", file);
      BoundarySpec bs;
      bs.shape = readShape(b, true);
      readKeys(b, boundaryKeys(), bs);
      // "open", "slipFaces" and "drainFaces" name box faces: "top" is "+y", "bottom" "-y", "none" none.
      for (auto [key, faces] : {std::pair{"open", &bs.openFaces}, std::pair{"slipFaces", &bs.slipFaces},
                                std::pair{"drainFaces", &bs.drainFaces}}) {
        std::vector<std::string> named;
        for (const std::string& face : *faces)
          if (face != "none") named.push_back(face == "top" ? "+y" : face == "bottom" ? "-y" : face);
        *faces = named;
        if (!faces->empty() && bs.shape.kind != ShapeSpec::Kind::Box)
          fail(file, b.pathOf(key), describe(b.raw(key)), std::string("\"") + key + "\" only on a box boundary");
      }
      // An open face has no wall samples, so it could not drain: say so rather than drain nothing.
      for (const std::string& face : bs.drainFaces)
        if (std::find(bs.openFaces.begin(), bs.openFaces.end(), face) != bs.openFaces.end())
          fail(file, b.pathOf("drainFaces"), describe(b.raw("drainFaces")),
               "faces that are not open (\"" + face + "\" is in \"open\": an open face has no wall to drain through)");
      b.rejectUnknownKeys();
      scene.boundaries.push_back(bs);
    }
  }

  if (top.has("output")) {
    ObjectReader o = top.object("output");
    readKeys(o, outputKeys(), scene.output);
    if (scene.output.surfaceVoxel > 0 && scene.output.surfaceVoxel < scene.simulation.particleSpacing / 8)
      fail(file, "output.surfaceVoxel", describe(o.raw("surfaceVoxel")),
           "0 or at least particleSpacing / 8 = " + std::to_string(scene.simulation.particleSpacing / 8) + " m");
    o.rejectUnknownKeys();
  }

  if (top.has("camera")) {
    ObjectReader c = top.object("camera");
    scene.camera.given = true;
    readKeys(c, cameraKeys(), scene.camera);
    if ((scene.camera.position - scene.camera.lookAt).norm() < 1e-9)
      fail(file, "camera.lookAt", describe(c.raw("lookAt")), "a point other than camera.position");
    c.rejectUnknownKeys();
  }

  top.rejectUnknownKeys();
  return scene;
}

void applyOverride(OrderedJson& document, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(file + ": --set " + assignment + ": expected path=value, e.g. simulation.particleSpacing=0.01");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  OrderedJson value;
  try {
    value = OrderedJson::parse(text);
  } catch (const std::exception&) {
    value = text;  // a bare word is a string
  }
  OrderedJson* node = &document;
  std::stringstream parts(path);
  std::string part, walked;
  while (std::getline(parts, part, '.')) {
    walked += (walked.empty() ? "" : ".") + part;
    if (node->is_array()) {
      std::size_t index = 0;
      try {
        index = std::stoul(part);
      } catch (const std::exception&) {
        throw SceneError(file + ": --set " + path + ": " + walked + " is an array; expected an index 0.." +
                         std::to_string(node->size()));
      }
      if (index >= node->size())
        throw SceneError(file + ": --set " + path + ": index " + part + " out of range; the array has " +
                         std::to_string(node->size()) + " elements");
      node = &(*node)[index];
    } else if (node->is_object() || node->is_null()) {
      node = &(*node)[part];
    } else {
      throw SceneError(file + ": --set " + path + ": " + walked + " is not an object or array");
    }
  }
  *node = value;
}

namespace {
OrderedJson readJsonFile(const std::string& file, const char* cannotOpen) {
  std::ifstream in(file);
  if (!in) throw SceneError(file + ": " + cannotOpen);
  try {
    return OrderedJson::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw SceneError(file + ": malformed JSON: " + e.what());
  }
}
}  // namespace

Scene loadScene(const std::string& file, const std::vector<std::string>& overrides) {
  OrderedJson document = readJsonFile(file, "cannot open the scene file (does it exist and is it readable?)");
  for (const auto& o : overrides) applyOverride(document, o, file);
  return parseScene(document, file);
}

Scene loadRunScene(const std::string& runJson, const std::vector<std::string>& overrides) {
  const OrderedJson document = readJsonFile(runJson, "cannot open (is this the output folder of a silt run?)");
  if (!document.is_object() || !document.contains("scene"))
    throw SceneError(runJson + ": no \"scene\" key (not a silt run.json)");
  OrderedJson scene = document.at("scene");
  for (const auto& o : overrides) applyOverride(scene, o, runJson);
  return parseScene(scene, runJson);
}

}  // namespace silt

// The scene schema (scene/scene_schema.h) is the one source of the keys:
// the docs' tables must be what it prints, the parser must accept every key
// it lists and refuse each one out of its range, and run.json must carry
// every key back.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "silt/scene/scene_parser.h"
#include "silt/scene/scene_schema.h"
#include "test_support.h"

using namespace silt;

namespace {

// The key table that follows "## <section>" in docs/scene-format.md.
std::string docsTable(const std::string& section) {
  std::ifstream in(test::sourcePath("docs/scene-format.md"));
  std::string line, table;
  bool inSection = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      if (inSection && !table.empty()) break;
      inSection = line == "## " + section;
      continue;
    }
    if (!inSection) continue;
    if (line.rfind("|", 0) == 0) table += line + "\n";
    else if (!table.empty()) break;
  }
  return table;
}

OrderedJson minimalScene() {
  return OrderedJson::parse(R"({ "domain": { "min": [0, 0, 0], "max": [1, 1, 1] },
    "materials": { "water": { "density": 1000 }, "sand": { "type": "sand", "density": 1600 } },
    "bodies": [ { "material": "water", "box": { "min": [0.1, 0.1, 0.1], "max": [0.2, 0.2, 0.2] } },
                { "material": "sand", "box": { "min": [0.5, 0.1, 0.1], "max": [0.6, 0.2, 0.2] } } ],
    "emitters": [ { "material": "water", "type": "jet", "center": [0.5, 0.8, 0.5], "direction": [0, -1, 0],
                    "radius": 0.02, "speed": 1, "end": 5 },
                  { "material": "water", "type": "rain", "box": { "min": [0, 0.9, 0], "max": [1, 1, 1] },
                    "rate": 10, "end": 5 } ],
    "boundaries": [ { "box": { "min": [0, 0, 0], "max": [1, 1, 1] } } ],
    "camera": { "position": [0.5, 0.5, 3], "lookAt": [0.5, 0.5, 0.5] } })");
}

template <class Section>
void expectEveryKeyChecked(const std::vector<KeySpec<Section>>& keys, const std::string& prefix,
                           const std::function<OrderedJson&(OrderedJson&)>& section) {
  for (const auto& k : keys) {
    if (k.lo >= k.hi) continue;  // strings, vectors, booleans: their type is checked, not a range
    const bool integer = std::holds_alternative<int Section::*>(k.field);
    auto value = [integer](double x) { return integer ? OrderedJson(static_cast<long long>(x)) : OrderedJson(x); };
    OrderedJson scene = minimalScene();
    section(scene)[k.key] = value(k.hi * 2 + 1);
    try {
      (void)parseScene(scene, "schema-test.json");
      ADD_FAILURE() << prefix << k.key << " = " << k.hi * 2 + 1 << " was accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(prefix + k.key + ": found"), std::string::npos) << e.what();
    }
    section(scene)[k.key] = value(k.lo);  // the bound itself is allowed
    if (std::string(k.key) == "maxTimeStep") continue;  // it must stay over minTimeStep
    EXPECT_NO_THROW((void)parseScene(scene, "schema-test.json")) << prefix << k.key << " = " << k.lo;
  }
}

}  // namespace

TEST(SceneSchema, DocsTablesAreTheSchemas) {
  EXPECT_EQ(docsTable("simulation"), markdownKeyTable(simulationKeys()))
      << "docs/scene-format.md, ## simulation: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("materials"), markdownKeyTable(materialKeys()))
      << "docs/scene-format.md, ## materials: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("bodies"), markdownKeyTable(bodyKeys()))
      << "docs/scene-format.md, ## bodies: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("shapes: box"), markdownKeyTable(boxKeys()))
      << "docs/scene-format.md, ## shapes: box: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("shapes: sphere"), markdownKeyTable(sphereKeys()))
      << "docs/scene-format.md, ## shapes: sphere: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("shapes: plane"), markdownKeyTable(planeKeys()))
      << "docs/scene-format.md, ## shapes: plane: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("shapes: mesh"), markdownKeyTable(meshKeys()))
      << "docs/scene-format.md, ## shapes: mesh: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("emitters: jet"), markdownKeyTable(jetKeys()))
      << "docs/scene-format.md, ## emitters: jet: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("emitters: rain"), markdownKeyTable(rainKeys()))
      << "docs/scene-format.md, ## emitters: rain: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("boundaries"), markdownKeyTable(boundaryKeys()))
      << "docs/scene-format.md, ## boundaries: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("output"), markdownKeyTable(outputKeys()))
      << "docs/scene-format.md, ## output: replace the table by the one `silt keys` prints";
  EXPECT_EQ(docsTable("camera"), markdownKeyTable(cameraKeys()))
      << "docs/scene-format.md, ## camera: replace the table by the one `silt keys` prints";
}

TEST(SceneSchema, ParserChecksEveryKeysRange) {
  expectEveryKeyChecked<SimulationSpec>(simulationKeys(), "simulation.",
                                        [](OrderedJson& s) -> OrderedJson& { return s["simulation"]; });
  expectEveryKeyChecked<MaterialSpec>(materialKeys(), "materials.sand.",
                                      [](OrderedJson& s) -> OrderedJson& { return s["materials"]["sand"]; });
  expectEveryKeyChecked<BoundarySpec>(boundaryKeys(), "boundaries[0].",
                                      [](OrderedJson& s) -> OrderedJson& { return s["boundaries"][0]; });
  expectEveryKeyChecked<OutputSpec>(outputKeys(), "output.", [](OrderedJson& s) -> OrderedJson& { return s["output"]; });
  expectEveryKeyChecked<CameraSpec>(cameraKeys(), "camera.", [](OrderedJson& s) -> OrderedJson& { return s["camera"]; });
  expectEveryKeyChecked<BodySpec>(bodyKeys(), "bodies[1].",
                                  [](OrderedJson& s) -> OrderedJson& { return s["bodies"][1]; });
  expectEveryKeyChecked<EmitterSpec>(jetKeys(), "emitters[0].",
                                     [](OrderedJson& s) -> OrderedJson& { return s["emitters"][0]; });
  expectEveryKeyChecked<EmitterSpec>(rainKeys(), "emitters[1].",
                                     [](OrderedJson& s) -> OrderedJson& { return s["emitters"][1]; });
  // The shapes: a sphere body, a mesh body (its transform beside "mesh"), a plane boundary.
  auto withShapes = [](OrderedJson& s) -> OrderedJson& {
    s["bodies"][0] = OrderedJson::parse(R"({ "material": "water", "sphere": { "center": [0.3, 0.5, 0.5], "radius": 0.05 } })");
    s["bodies"][1] = OrderedJson::parse(R"({ "material": "sand", "mesh": "tests/data/cube.obj", "scale": 0.05,
                                             "translate": [0.7, 0.5, 0.5] })");
    s["boundaries"].push_back(OrderedJson::parse(R"({ "plane": { "point": [0, 0.01, 0], "normal": [0, 1, 0] } })"));
    return s;
  };
  expectEveryKeyChecked<ShapeSpec>(sphereKeys(), "bodies[0].sphere.",
                                   [&](OrderedJson& s) -> OrderedJson& { return withShapes(s)["bodies"][0]["sphere"]; });
  expectEveryKeyChecked<Transform>(meshKeys(), "bodies[1].",
                                   [&](OrderedJson& s) -> OrderedJson& { return withShapes(s)["bodies"][1]; });
}

// A transform's scale is one number or one per axis, each in range; box faces
// are one name or an array of them, and only on a box.
TEST(SceneSchema, ShapeKeysReadTheirForms) {
  OrderedJson scene = minimalScene();
  scene["bodies"][1] = OrderedJson::parse(R"({ "material": "sand", "mesh": "tests/data/cube.obj",
                                               "scale": [0.05, 0.1, 0.05], "translate": [0.7, 0.5, 0.5] })");
  scene["boundaries"][0]["open"] = "top";
  scene["boundaries"][0]["slipFaces"] = OrderedJson::array({"-z", "+z", "none"});
  const Scene parsed = parseScene(scene, "schema-test.json");
  EXPECT_EQ(parsed.bodies[1].shape.transform.scale, Vec3d(0.05, 0.1, 0.05));
  EXPECT_EQ(parsed.boundaries[0].openFaces, std::vector<std::string>{"+y"});
  EXPECT_EQ(parsed.boundaries[0].slipFaces, (std::vector<std::string>{"-z", "+z"}));
  // run.json writes the shapes through the same tables, and reads back to the same scene.
  const OrderedJson j = sceneToJson(parsed);
  for (const auto& k : meshKeys()) EXPECT_TRUE(j["bodies"][1].contains(k.key)) << k.key;
  EXPECT_EQ(j["boundaries"][0]["open"], OrderedJson::array({"+y"}));
  EXPECT_EQ(sceneToJson(parseScene(j, "run.json")), j);
  auto rejected = [&](OrderedJson bad, const std::string& message) {
    try {
      (void)parseScene(bad, "schema-test.json");
      ADD_FAILURE() << "accepted: " << message;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  OrderedJson bad = scene;
  bad["bodies"][1]["scale"] = OrderedJson::array({0.05, 0, 0.05});
  rejected(bad, "bodies[1].scale: found [0.05,0,0.05]; expected an array of 3 numbers, each in [1e-9, 1e9], or one such number");
  bad = scene;
  bad["boundaries"].push_back(OrderedJson::parse(R"({ "sphere": { "center": [0.5, 0.5, 0.5], "radius": 0.1 }, "open": "top" })"));
  rejected(bad, "boundaries[1].open: found \"top\"; expected \"open\" only on a box boundary");
  bad = scene;
  bad["boundaries"][0]["open"] = "up";
  rejected(bad, "boundaries[0].open: found \"up\"; expected one of \"none\", \"top\"");
  // drainFaces reads like the others, and a face cannot be open and drain.
  bad = scene;
  bad["boundaries"][0]["drainFaces"] = OrderedJson::array({"bottom", "-x"});
  EXPECT_EQ(parseScene(bad, "schema-test.json").boundaries[0].drainFaces, (std::vector<std::string>{"-y", "-x"}));
  bad["boundaries"][0]["drainFaces"] = "top";
  rejected(bad, "boundaries[0].drainFaces: found \"top\"; expected faces that are not open (\"+y\" is in \"open\"");
}

TEST(SceneSchema, RunJsonCarriesEveryKey) {
  const Scene scene = parseScene(minimalScene(), "schema-test.json");
  const OrderedJson j = sceneToJson(scene);
  for (const auto& k : simulationKeys()) EXPECT_TRUE(j["simulation"].contains(k.key)) << k.key;
  for (const auto& k : materialKeys()) {
    if (std::string(k.key) == "absorptionSpeed") continue;  // echoed only when given (it excludes absorptionRate)
    EXPECT_TRUE(j["materials"]["sand"].contains(k.key)) << k.key;
    EXPECT_EQ(j["materials"]["water"].contains(k.key), !k.sandOnly) << k.key;
  }
  for (const auto& k : boundaryKeys()) EXPECT_TRUE(j["boundaries"][0].contains(k.key)) << k.key;
  for (const auto& k : outputKeys()) EXPECT_TRUE(j["output"].contains(k.key)) << k.key;
  for (const auto& k : cameraKeys()) EXPECT_TRUE(j["camera"].contains(k.key)) << k.key;
  for (const auto& k : bodyKeys()) {
    EXPECT_TRUE(j["bodies"][1].contains(k.key)) << k.key;
    EXPECT_EQ(j["bodies"][0].contains(k.key), !k.sandOnly) << k.key;
  }
  for (const auto& k : jetKeys()) EXPECT_TRUE(j["emitters"][0].contains(k.key)) << k.key;
  for (const auto& k : rainKeys()) EXPECT_TRUE(j["emitters"][1].contains(k.key)) << k.key;
  for (const auto& k : boxKeys()) {
    EXPECT_TRUE(j["domain"].contains(k.key)) << k.key;
    EXPECT_TRUE(j["bodies"][0]["box"].contains(k.key)) << k.key;
    EXPECT_TRUE(j["emitters"][1]["box"].contains(k.key)) << k.key;
  }
  // And it reads back to the same scene.
  EXPECT_EQ(sceneToJson(parseScene(j, "run.json")), j);
}

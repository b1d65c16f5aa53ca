#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;
namespace fs = std::filesystem;

using test::CommandResult;
using test::runSilt;

// Every file of the bad-scene corpus is refused with exit code 2, a message
// that names the file, the JSON path and what is allowed, and no output.
TEST(SceneErrors, CorpusIsRejectedWithClearMessages) {
  std::ifstream list(test::sourcePath("tests/bad_scenes/expected.txt"));
  std::string line;
  int checked = 0;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto bar = line.find('|');
    const std::string file = line.substr(0, bar), expected = line.substr(bar + 1);
    const std::string scene = test::sourcePath("tests/bad_scenes/" + file);
    const fs::path out = fs::temp_directory_path() / ("silt_bad_" + file);
    fs::remove_all(out);
    const CommandResult r = runSilt("run " + scene + " -q -o " + out.string());
    EXPECT_EQ(r.exitCode, 2) << file << ": " << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << file << ": got\n" << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << file << ": the message must name the file";
    EXPECT_FALSE(fs::exists(out)) << file << ": nothing may be written";
    ++checked;
  }
  // Every scene of the corpus has its line, and every line was checked.
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(test::sourcePath("tests/bad_scenes")))
    scenes += entry.path().extension() == ".json";
  EXPECT_EQ(checked, scenes);
  EXPECT_GE(checked, 19);
}

TEST(SceneErrors, MissingSceneFileAndBadSetExitWithTwo) {
  EXPECT_EQ(runSilt("run /nonexistent/scene.json -q").exitCode, 2);
  const CommandResult r = runSilt("run " + test::sourcePath("scenes/hydrostatic.json") +
                                  " -q --set materials.water.density=-5 -o /tmp/silt_never");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("materials.water.density: found -5"), std::string::npos) << r.output;
  EXPECT_EQ(runSilt("run").exitCode, 2);
  EXPECT_EQ(runSilt("frobnicate").exitCode, 2);
}

TEST(SceneErrors, HelpExitsWithZero) {
  const CommandResult r = runSilt("run --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("--set"), std::string::npos);
}

TEST(SceneParser, DefaultsAndOverrides) {
  const Scene s = loadScene(test::sourcePath("scenes/dam_break.json"),
                            {"simulation.particleSpacing=0.01", "bodies.0.velocity=[1,0,0]", "output.fps=10"});
  EXPECT_DOUBLE_EQ(s.simulation.particleSpacing, 0.01);
  EXPECT_DOUBLE_EQ(s.bodies[0].velocity[0], 1.0);
  EXPECT_DOUBLE_EQ(s.output.fps, 10);
  EXPECT_DOUBLE_EQ(s.simulation.speedOfSound, 0.0);  // resolved by buildWorld
  const World w = buildWorld(s);
  // c = 10 v_max with v_max >= sqrt(2 g H), H the column top above the floor (0.114 + 0.02 m).
  EXPECT_GE(w.params.speedOfSound, 10 * std::sqrt(2 * 9.81 * 0.13));
  // The resolved scene round-trips through run.json's form.
  const Scene again = parseScene(sceneToJson(w.scene), "run.json");
  EXPECT_DOUBLE_EQ(again.simulation.speedOfSound, w.scene.simulation.speedOfSound);
  EXPECT_EQ(again.bodies.size(), 1u);
}

TEST(SceneParser, OverrideOfMissingIndexIsAnError) {
  EXPECT_THROW(loadScene(test::sourcePath("scenes/dam_break.json"), {"bodies.5.velocity=[1,0,0]"}), SceneError);
  EXPECT_THROW(loadScene(test::sourcePath("scenes/dam_break.json"), {"novalue"}), SceneError);
}

// Every shipped scene parses, builds and takes a step (the paper's scenes at a
// preview spacing, so that the test is quick); the documented list in
// docs/scenes.md names each of them.
TEST(ShippedScenes, EveryOneBuildsAndSteps) {
  std::ifstream doc(test::sourcePath("docs/scenes.md"));
  std::stringstream docText;
  docText << doc.rdbuf();
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("scenes"))) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    EXPECT_NE(docText.str().find("`" + name + "`"), std::string::npos) << "docs/scenes.md must describe it";
    // Each scene settles for 0.02 s (simulation.settleTime; the tank's 1.5 s is shortened): the
    // settling is stepped for every scene, not waited for.
    World w = test::loadWorld("scenes/" + name, {"simulation.particleSpacing=0.01", "simulation.settleTime=0.02"});
    EXPECT_TRUE(w.particles.size() > 0 || !w.emitters.empty());
    const double t = 0.01;
    EXPECT_NO_THROW(advanceTo(w, t));
    EXPECT_EQ(w.time, t);
    ++count;
  }
  EXPECT_GE(count, 10);
}

// The late-state benchmark scenes (bench/scenes/README.md) build and step too,
// and hold both phases.
TEST(ShippedScenes, EveryBenchSceneBuildsAndSteps) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("bench/scenes"))) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    World w = test::loadWorld("bench/scenes/" + name, {"simulation.particleSpacing=0.01"});
    bool water = false, sand = false;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      (w.materials[w.particles.material[i]].isSand ? sand : water) = true;
    EXPECT_TRUE(water && sand);
    EXPECT_NO_THROW(advanceTo(w, 0.01));
    ++count;
  }
  EXPECT_EQ(count, 3);
}

// A sound speed far too low lets the water compress by half: the run stops in
// the density stage with exit code 3, naming the particle and the limit, and
// the frames written before it stay.
// A water ball thrown at 10 m/s into a container whose sound speed (2 m/s)
// cannot stop it: it goes through the +x wall after frame 1. The run stops
// with exit 3, names the particle, the wall and the face, and keeps frame 1's
// checkpoint, from which it resumes.
TEST(SimulationErrors, AParticleThroughAWallStopsTheRunWithThree) {
  const fs::path dir = fs::temp_directory_path() / "silt_wall_escape";
  fs::remove_all(dir);
  const CommandResult r = runSilt("run " + test::sourcePath("tests/data/escape.json") + " -o " + dir.string() + " -q");
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("the integration stage"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("passed through boundaries[0] (box container, +x face)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the last good checkpoint is"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "particles_000001.ply"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.silt"));
  EXPECT_FALSE(fs::exists(dir / "particles_000002.ply"));
}

TEST(SimulationErrors, DensityErrorAboveTheLimitExitsWithThree) {
  const fs::path dir = fs::temp_directory_path() / "silt_density_error";
  fs::remove_all(dir);
  const CommandResult r = runSilt("run " + test::sourcePath("scenes/dam_break.json") + " -o " + dir.string() +
                                  " -q --set simulation.speedOfSound=0.3 --end 0.3");
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("the density stage"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("simulation.maxDensityError"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "particles_000000.ply"));
}

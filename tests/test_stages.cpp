// The stage list that buildWorld makes from the scene (sim/stage.h): a process
// the scene does not need has no stage, and the order is docs/model.md's.
#include <gtest/gtest.h>

#include "silt/scene/scene_parser.h"
#include "silt/sim/step.h"
#include "test_support.h"

namespace silt {
namespace {

// Built without SILT_TEST_SET, since the list depends on the settings.
std::string stagesOf(const std::string& scene, const std::vector<std::string>& overrides = {}) {
  return describeStages(buildWorld(loadScene(test::sourcePath(scene), overrides)).stages);
}

TEST(Stages, WaterOnlyRunsNoPorousOrGranularStage) {
  EXPECT_EQ(stagesOf("scenes/dam_break.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0"}),
            "neighbours, material laws, density, non-pressure forces, pressure, velocity, positions, "
            "emit and remove");
}

TEST(Stages, SceneSettingsAddTheirStages) {
  EXPECT_EQ(stagesOf("scenes/dam_break.json", {"simulation.viscositySolver=implicit", "simulation.xsph=0.1"}),
            "neighbours, material laws, density, non-pressure forces, implicit viscosity, pressure, velocity, xsph, "
            "positions, emit and remove");
  // Sand and water, a sticky mesh.
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0"}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, velocity, granular stress, wall friction, stickiness, rigid clusters, positions, "
            "emit and remove");
  // The same with the Drucker-Prager sand: its stress solve replaces the rigid test, friction and clusters.
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0",
                                                "materials.sand.granularModel=\"druckerPrager\""}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, velocity, wall friction, stickiness, plastic stress, positions, emit and remove");
  // With DFSPH the stress solve runs jointly with a correction of the density pressure and the wall friction.
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0",
                                                "simulation.pressureSolver=\"dfsph\"",
                                                "materials.sand.granularModel=\"druckerPrager\""}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, velocity, stickiness, plastic stress with pressure, positions, emit and remove");
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0",
                                                "simulation.pressureSolver=\"dfsph\"",
                                                "simulation.granularCoupling=\"sequential\"",
                                                "materials.sand.granularModel=\"druckerPrager\""}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, velocity, wall friction, stickiness, plastic stress, positions, emit and remove");
  // The drag between water and sand comes after the velocity, before the sand's own stages.
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0",
                                                "simulation.interphaseDrag=\"darcyForchheimer\""}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, velocity, interphase drag, granular stress, wall friction, stickiness, rigid clusters, "
            "positions, emit and remove");
  // So does the bed's skin friction, its alternative.
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0",
                                                "simulation.interphaseDrag=\"bedShear\""}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, velocity, bed shear, granular stress, wall friction, stickiness, rigid clusters, "
            "positions, emit and remove");
  // The pore pressure follows the pressure solve that it continues into the pores.
  EXPECT_EQ(stagesOf("scenes/fig1_bunny.json", {"simulation.viscositySolver=explicit", "simulation.xsph=0",
                                                "simulation.effectiveStress=\"terzaghi\""}),
            "neighbours, darcy flow, absorption, sand emission, material laws, density, non-pressure forces, "
            "pressure, pore pressure, velocity, granular stress, wall friction, stickiness, rigid clusters, "
            "positions, emit and remove");
}

// The list is the step: a world whose list is rebuilt steps the same bits,
// and one whose list lacks the granular stress moves its sand otherwise.
TEST(Stages, TheStepRunsTheList) {
  const Scene scene = loadScene(test::sourcePath("scenes/sandcastle.json"), {"simulation.particleSpacing=0.02"});
  World a = buildWorld(scene), b = buildWorld(scene), c = buildWorld(scene);
  b.stages = buildStages(b);
  std::erase_if(c.stages, [](const auto& stage) { return std::string(stage->name()) == "granular stress"; });
  ASSERT_EQ(c.stages.size() + 1, a.stages.size());
  for (int k = 0; k < 20; ++k) {
    const Real dt = chooseTimeStep(a);
    step(a, dt);
    step(b, dt);
    step(c, dt);
  }
  ASSERT_EQ(a.particles.size(), b.particles.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    ASSERT_EQ(a.particles.position[i], b.particles.position[i]);
    ASSERT_EQ(a.particles.velocity[i], b.particles.velocity[i]);
    differs = differs || a.particles.velocity[i] != c.particles.velocity[i];
  }
  EXPECT_TRUE(differs);
  EXPECT_GT(a.times.neighbours, 0);
  EXPECT_GT(a.times.granular, 0);
}

}  // namespace
}  // namespace silt

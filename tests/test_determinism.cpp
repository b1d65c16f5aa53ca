#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "silt/io/checkpoint.h"
#include "silt/io/frame.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {
std::vector<std::string> framesWithThreads(int threads) {
  omp_set_num_threads(threads);
  // A dam break with a jet: reordering, emission and splashes all happen.
  World w = test::loadWorld(
      "scenes/dam_break.json",
      {"simulation.particleSpacing=0.006", "simulation.reorderEvery=3",
       R"(emitters=[{"material":"water","type":"jet","center":[0.3,0.12,0.01],"direction":[-1,-0.5,0],"radius":0.008,"speed":1.5,"start":0.01,"end":0.1}])"});
  std::vector<std::string> frames;
  for (int k = 1; k <= 3; ++k) {
    advanceTo(w, 0.04 * k);
    frames.push_back(encodePly(collectFrame(w, k)));
  }
  omp_set_num_threads(omp_get_num_procs());
  return frames;
}
}  // namespace

// Same scene, same seed: bitwise identical frames with 1 and 2 threads.
TEST(Determinism, OneAndTwoThreadsGiveIdenticalFrames) {
  const auto one = framesWithThreads(1), two = framesWithThreads(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) EXPECT_TRUE(one[k] == two[k]) << "frame " << k + 1 << " differs";
  EXPECT_NE(one.front(), one.back());  // the scene does move
}

// The granular stages (rigid test, union-find clusters, projection) too.
TEST(Determinism, SandColumnIsIdenticalWithOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    World w = test::loadWorld("scenes/sand_column.json", {"simulation.reorderEvery=3"});
    advanceTo(w, 0.15);
    omp_set_num_threads(omp_get_num_procs());
    return encodePly(collectFrame(w, 1));
  };
  EXPECT_TRUE(run(1) == run(2));
}

// And the porous stages: Darcy diffusion and absorption.
TEST(Determinism, SoakingSandIsIdenticalWithOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    World w = test::loadWorld("tests/data/soak.json", {"simulation.reorderEvery=3", "simulation.minFluidMass=0.9"});
    advanceTo(w, 0.06);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_GT(w.ledger.absorbedCount, 0u);
    return encodePly(collectFrame(w, 1));
  };
  EXPECT_TRUE(run(1) == run(2));
}

// And the pore-pressure solve (ordered sums, warm starts carried by the
// particles through the reorders) under water.
TEST(Determinism, PorePressureIsIdenticalWithOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    World w = test::loadWorld("tests/data/submerged_bed.json", {"simulation.reorderEvery=3"});
    advanceTo(w, 0.05);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_GT(w.porePressureIterations, 0u);
    return encodeCheckpoint(w, 1);
  };
  EXPECT_TRUE(run(1) == run(2));
}

// Every shipped scene, coarsened (Δx = 8 mm) and run for 0.1 s, leaves the
// same whole state (every particle column, counters, emitters, ledger: the
// checkpoint bytes) with 1 and with 2 threads.
TEST(Determinism, EveryShippedSceneIsIdenticalWithOneAndTwoThreads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("scenes"))) {
    if (entry.path().extension() != ".json") continue;
    const std::string scene = "scenes/" + entry.path().filename().string();
    SCOPED_TRACE(scene);
    std::vector<std::string> overrides = {"simulation.particleSpacing=0.008", "simulation.reorderEvery=3"};
    // A settling phase (tank_at_rest.json: 1.5 s, nearly half of this test's
    // time) steps the same stages as the run: its first 0.05 s check them.
    std::ifstream file(entry.path());
    if (nlohmann::json::parse(file)["simulation"].contains("settleTime"))
      overrides.push_back("simulation.settleTime=0.05");
    auto run = [&](int threads) {
      omp_set_num_threads(threads);
      World w = test::loadWorld(scene, overrides);
      advanceTo(w, 0.1);
      omp_set_num_threads(omp_get_num_procs());
      return std::make_pair(encodeCheckpoint(w, 1), w.steps);
    };
    const auto one = run(1), two = run(2);
    EXPECT_GT(one.second, 10u);
    EXPECT_TRUE(one.first == two.first) << "the state after 0.1 s differs between 1 and 2 threads";
    ++count;
  }
  EXPECT_GE(count, 10);
}

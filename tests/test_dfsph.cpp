// The DFSPH pressure solver (simulation.pressureSolver = "dfsph", fluid/dfsph.h)
// from the scene file on: its steps, its density error, determinism and exact
// restarts. It is experimental: a tank at rest does not settle yet (docs/model.md).
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>

#include "silt/io/checkpoint.h"
#include "silt/io/frame.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {
// The scene caps the step at 0.5 ms for WCSPH; DFSPH is given room.
const std::vector<std::string> kDamBreak = {"simulation.particleSpacing=0.005", "simulation.pressureSolver=dfsph",
                                            "simulation.maxTimeStep=0.01"};

double meanCompression(const World& w) {
  double sum = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    sum += std::max(0.0, double(compression(w.particles.density[i], w.materials[w.particles.material[i]],
                                            w.particles.mass[i])));
  return sum / double(w.particles.size());
}

// Runs w to 0.3 s, checking the mean compression at every 0.05 s against the
// solver's 0.05 % plus what one step moves (0.1 % in all).
void expectHoldsItsDensityFor0p3s(World& w) {
  for (int k = 1; k <= 6; ++k) {
    advanceTo(w, 0.05 * k);
    EXPECT_LT(meanCompression(w), 1e-3) << "t = " << 0.05 * k;
  }
}

// The dam break with these overrides run to 0.1 s on the given threads: its
// checkpoint bytes and density iterations.
std::pair<std::string, std::uint64_t> damBreakWithThreads(const std::vector<std::string>& overrides, int threads) {
  omp_set_num_threads(threads);
  World w = test::loadWorld("scenes/dam_break.json", overrides);
  advanceTo(w, 0.1);
  omp_set_num_threads(omp_get_num_procs());
  return {encodeCheckpoint(w, 1), w.densityIterations};
}
}  // namespace

// The dam break with DFSPH: every particle stays in the tank, the density
// error at the end of each 0.05 s is within the solver's 0.05 % mean (plus
// what one step moves, bounded by 0.1 %), and the velocity CFL takes steps at
// least 5 times longer than WCSPH's acoustic CFL in the same scene.
TEST(Dfsph, DamBreakHoldsItsDensityWithLongerSteps) {
  World dfsph = test::loadWorld("scenes/dam_break.json", kDamBreak);
  // The reference names its solvers, so that SILT_TEST_SET's DFSPH settings do not turn it into DFSPH.
  World wcsph = test::loadWorld("scenes/dam_break.json", {"simulation.particleSpacing=0.005",
                                                          "simulation.pressureSolver=wcsph",
                                                          "simulation.viscositySolver=explicit"});
  ASSERT_STREQ(dfsph.pressureSolver->name(), "dfsph");
  ASSERT_STREQ(wcsph.pressureSolver->name(), "wcsph");
  const std::size_t n = dfsph.particles.size();
  expectHoldsItsDensityFor0p3s(dfsph);
  advanceTo(wcsph, 0.3);
  EXPECT_EQ(dfsph.particles.size(), n);
  EXPECT_EQ(dfsph.ledger.removedCount[0], 0u);
  EXPECT_GT(dfsph.densityIterations, dfsph.steps);  // at least one iteration per step
  EXPECT_LT(5 * dfsph.steps, wcsph.steps) << "DFSPH " << dfsph.steps << " steps, WCSPH " << wcsph.steps;
  std::printf("dam break, 0.3 s: %zu particles, DFSPH %llu steps (%llu density iterations), WCSPH %llu steps\n", n,
              (unsigned long long)dfsph.steps, (unsigned long long)dfsph.densityIterations, (unsigned long long)wcsph.steps);
}

// Same scene, same seed: the same bits with 1 and 2 threads (the solver's
// means are summed in a fixed order, so the iteration counts agree).
TEST(Dfsph, IdenticalWithOneAndTwoThreads) {
  std::vector<std::string> overrides = kDamBreak;
  overrides.push_back("simulation.reorderEvery=3");
  const auto one = damBreakWithThreads(overrides, 1), two = damBreakWithThreads(overrides, 2);
  EXPECT_EQ(one.second, two.second);
  EXPECT_TRUE(one.first == two.first);
}

// A checkpoint holds the warm starts (particles.pressure and
// divergencePressure): resuming gives the same bits as running on.
TEST(Dfsph, RestartIsExact) {
  World a = test::loadWorld("scenes/dam_break.json", kDamBreak);
  advanceTo(a, 0.05);
  const std::filesystem::path dir = test::freshDir("dfsph_restart");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "checkpoint.silt").string();
  writeCheckpoint(a, 1, path);
  World b = test::loadWorld("scenes/dam_break.json", kDamBreak);
  readCheckpoint(path, b);
  advanceTo(a, 0.1);
  advanceTo(b, 0.1);
  EXPECT_TRUE(encodeCheckpoint(a, 2) == encodeCheckpoint(b, 2));
}

// pressureAcceleration "chebyshev": the dam break holds the same density
// bound as the plain iterations (its stopping mean also counts an overshot
// pressure's expansion), loses nothing, takes fewer density iterations, and
// gives the same bits with 1 and 2 threads.
TEST(Dfsph, ChebyshevHoldsTheDensityInFewerIterations) {
  std::vector<std::string> chebyshev = kDamBreak, none = kDamBreak;
  chebyshev.push_back("simulation.pressureAcceleration=chebyshev");
  none.push_back("simulation.pressureAcceleration=none");  // named, so that SILT_TEST_SET does not change it
  World plain = test::loadWorld("scenes/dam_break.json", none);
  World fast = test::loadWorld("scenes/dam_break.json", chebyshev);
  const std::size_t n = fast.particles.size();
  expectHoldsItsDensityFor0p3s(fast);
  advanceTo(plain, 0.3);
  EXPECT_EQ(fast.particles.size(), n);
  EXPECT_EQ(fast.ledger.removedCount[0], 0u);
  EXPECT_LT(fast.densityIterations, plain.densityIterations);
  std::printf("dam break, 0.3 s: density iterations %llu (chebyshev) against %llu (plain), steps %llu and %llu\n",
              (unsigned long long)fast.densityIterations, (unsigned long long)plain.densityIterations,
              (unsigned long long)fast.steps, (unsigned long long)plain.steps);
  const auto one = damBreakWithThreads(chebyshev, 1), two = damBreakWithThreads(chebyshev, 2);
  EXPECT_EQ(one.second, two.second);
  EXPECT_TRUE(one.first == two.first);
}

// A target within rounding of the clock (3 x 0.1 summed in binary is
// 0.30000000000000004, a frame time at 30 fps is 0.3) is reached without a
// step. A step of 5e-17 s asked DFSPH for the pressure that removes the
// density error in that time, ~1/dt^2; the next step then failed with a step
// of 4e-15 s (a standing druckerPrager column, found in a script that advanced
// in chunks of 0.1 s through the Python module).
TEST(Dfsph, ATargetWithinRoundingOfNowTakesNoStep) {
  World w = test::loadWorld("scenes/dam_break.json", kDamBreak);
  advanceTo(w, 0.3);
  const std::uint64_t steps = w.steps;
  const double sum = 0.1 + 0.1 + 0.1;
  ASSERT_GT(sum, 0.3);  // the case: a target a few ulps past now
  advanceTo(w, sum);
  EXPECT_EQ(w.steps, steps);
  EXPECT_EQ(w.time, sum);
  advanceTo(w, 0.35);
  EXPECT_LT(meanCompression(w), 1e-3);
}

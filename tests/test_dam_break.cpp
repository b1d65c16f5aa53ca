// Dam break against Martin & Moyce 1952, n^2 = 2, a = 2.25 in (validation.md
// Table A): arrival time T(Z) of the surge front for 1.5 <= Z <= 4, one
// fitted start shift |dT| <= 0.2; mean error <= 10 %, max <= 20 %.
#include <gtest/gtest.h>

#include <cmath>

#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {
// Table A: T = t sqrt(2 g / a), Z = x / a.
const std::vector<std::pair<double, double>> kMartinMoyce = {
    {0.832, 1.217}, {1.219, 1.474}, {1.997, 2.292}, {2.547, 2.995}, {3.345, 4.134}, {4.034, 4.944}};

double arrival(const std::vector<std::pair<double, double>>& series, double z) {
  for (std::size_t k = 0; k + 1 < series.size(); ++k) {
    const auto [t0, z0] = series[k];
    const auto [t1, z1] = series[k + 1];
    if (z0 < z && z <= z1) return t0 + (z - z0) / (z1 - z0) * (t1 - t0);
  }
  return NAN;
}
}  // namespace

// The front every 2 ms, fitted to Table A, and the gates.
static void checkAgainstMartinMoyce(const std::vector<std::string>& overrides) {
  World w = test::loadWorld("scenes/dam_break.json", overrides);
  const double a = 0.057, timeScale = std::sqrt(2 * 9.81 / a);
  std::vector<std::pair<double, double>> front{{0.0, 1.0}};
  for (int k = 1; k <= 100; ++k) {
    advanceTo(w, 0.002 * k);
    double x = 0;
    for (const auto& p : w.particles.position) x = std::max(x, double(p[0]));
    front.emplace_back(w.time * timeScale, (x + 0.5 * w.params.spacing) / a);
  }
  const std::vector<double> levels{1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  double bestMean = 1e9, bestMax = 0, bestShift = 0;
  for (double shift = -0.2; shift <= 0.2001; shift += 0.01) {
    double sum = 0, worst = 0;
    for (double z : levels) {
      const double simulated = arrival(front, z) + shift, reference = arrival(kMartinMoyce, z);
      ASSERT_FALSE(std::isnan(simulated)) << "the front never reached Z = " << z;
      const double error = std::abs(simulated - reference) / reference;
      sum += error;
      worst = std::max(worst, error);
    }
    if (sum / levels.size() < bestMean) {
      bestMean = sum / levels.size();
      bestMax = worst;
      bestShift = shift;
    }
  }
  ::testing::Test::RecordProperty("meanError", test::figure(bestMean));
  ::testing::Test::RecordProperty("maxError", test::figure(bestMax));
  ::testing::Test::RecordProperty("startShift", test::figure(bestShift));
  EXPECT_LE(bestMean, 0.10) << "shift " << bestShift;
  EXPECT_LE(bestMax, 0.20) << "shift " << bestShift;
  EXPECT_EQ(w.ledger.removedCount[0], 0u);
}

TEST(Validation, DamBreakFrontFollowsMartinMoyce) { checkAgainstMartinMoyce({}); }

// The same with DFSPH at steps up to 10 ms, so that its velocity CFL sets
// them (0.2 s in about 190 steps, against 2,450 with WCSPH).
TEST(Validation, DamBreakFrontFollowsMartinMoyceWithDfsph) {
  checkAgainstMartinMoyce({"simulation.pressureSolver=\"dfsph\"", "simulation.maxTimeStep=0.01"});
}

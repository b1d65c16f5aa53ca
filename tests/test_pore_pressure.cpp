// The pore water's pressure and Terzaghi's effective stress
// (porous/pore_pressure.h, docs/model.md "Effective stress").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "silt/io/frame_reader.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {

// The worst relative deviation, over the layers of sand one spacing thick,
// of the layer's mean p_w from rho_w |g| (surface - y), for the layers below
// the top one (whose pressure is a fraction of one layer's weight).
double worstLayerDeviation(const World& w, double surface) {
  const ParticleStore& ps = w.particles;
  const double dx = w.params.spacing, rhoG = w.params.waterDensity * w.params.gravity.norm();
  std::map<int, std::pair<double, double>> layers;  // layer -> (sum p_w, sum hydrostatic)
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!w.materials[ps.material[i]].isSand) continue;
    const double y = ps.position[i][1];
    if (y > surface - 1.5 * dx) continue;
    auto& layer = layers[int(std::floor(y / dx))];
    layer.first += ps.porePressure[i];
    layer.second += rhoG * (surface - y);
  }
  double worst = 0;
  for (const auto& [index, sums] : layers) worst = std::max(worst, std::abs(sums.first / sums.second - 1));
  EXPECT_GE(layers.size(), 8u);
  return worst;
}

double sandTopFace(const World& w) {
  double top = -1e9;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (w.materials[w.particles.material[i]].isSand) top = std::max(top, double(w.particles.position[i][1]));
  return top + 0.5 * w.params.spacing;  // the top layer's particles fill half a spacing above their centres
}

}  // namespace

// A saturated bed with its water table at its top face, in air: the pore
// pressure is hydrostatic below the face, with either pressure solver (the
// solve does not read the sand's own pressure).
TEST(Validation, PorePressureIsHydrostaticInASaturatedBed) {
  for (const char* solver : {"wcsph", "dfsph"}) {
    World w = test::loadWorld("tests/data/saturated_bed.json",
                              {std::string("simulation.pressureSolver=\"") + solver + "\""});
    double worst = 0;
    for (double t = 0.2; t < 0.5 + 1e-9; t += 0.1) {
      advanceTo(w, t);
      worst = std::max(worst, worstLayerDeviation(w, sandTopFace(w)));
    }
    RecordProperty(std::string("worst_") + solver, std::to_string(worst));
    EXPECT_GT(w.porePressureReport.unknowns, 1000u) << solver;
    EXPECT_LT(worst, 0.05) << solver;
  }
}

// The same bed under 6 cm of water: the pores carry the weight of the water
// above the bed as well as their own, from the free surface down, in every
// sample from 1 s to 1.2 s (the water's start transient is over by then).
TEST(Validation, PorePressureUnderWaterIsTheWaterColumns) {
  World w = test::loadWorld("tests/data/submerged_bed.json");
  // The free surface from the water's volume over the box's floor area
  // (0.1 x 0.03 m), above the bed's top face; the WCSPH water is within
  // 1 % of its rest density.
  auto surface = [&] {
    double volume = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      if (!w.materials[w.particles.material[i]].isSand) volume += w.particles.mass[i] / w.params.waterDensity;
    return sandTopFace(w) + volume / (0.1 * 0.03);
  };
  double worst = 0;
  for (double t = 1.0; t < 1.2 + 1e-9; t += 0.1) {
    advanceTo(w, t);
    worst = std::max(worst, worstLayerDeviation(w, surface()));
  }
  RecordProperty("worst", std::to_string(worst));
  EXPECT_LT(worst, 0.05);
}

// Saturated sand is weaker than dry sand under the same load: a saturated
// column in air, whose pore water carries rho_w / rho_sat of its overburden
// and none of its friction, ends lower than the same column dry.
TEST(Validation, SaturatedColumnSlumpsLowerThanTheDryOne) {
  auto finalTop = [](std::vector<std::string> overrides) {
    overrides.push_back("materials.sand.granularModel=\"druckerPrager\"");
    World w = test::loadWorld("scenes/sand_column.json", overrides);
    const double first = test::columnTop(w);
    advanceTo(w, 0.6);
    return test::columnTop(w) / first;
  };
  const double dry = finalTop({});
  const double saturated = finalTop({"bodies.0.saturation=1", "simulation.effectiveStress=\"terzaghi\""});
  RecordProperty("dry", std::to_string(dry));
  RecordProperty("saturated", std::to_string(saturated));
  // The top of one run moves by 1-3 % with rounding (docs/model.md); the
  // pore pressure halves the friction's normal stress.
  EXPECT_LT(saturated, 0.9 * dry);
}

// From the scene file through `silt run` to the frames a user opens: the PLY
// carries porePressure, hydrostatic in the bed, and stats.jsonl the solve.
TEST(PorePressure, RunWritesItToTheFramesAndStats) {
  const auto dir = test::freshDir("pore_pressure_run");
  const test::CommandResult r = test::runSilt("run " + test::sourcePath("tests/data/saturated_bed.json") +
                                              " --end 0.1 --threads 2 --no-preview -o " + dir.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Frame f = readPlyFrame((dir / "particles_000002.ply").string());
  const std::vector<float> pw = frameColumn(f, "porePressure");
  ASSERT_EQ(pw.size(), f.count);
  double top = 0;
  for (std::size_t k = 0; k < f.count; ++k) top = std::max(top, double(f.position[3 * k + 1]));
  top += 0.0025;  // half the spacing
  double sum = 0, hydrostatic = 0;
  for (std::size_t k = 0; k < f.count; ++k) {
    const double y = f.position[3 * k + 1];
    if (y > 0.01) continue;  // the two bottom layers
    sum += pw[k];
    hydrostatic += 1000 * 9.81 * (top - y);
  }
  EXPECT_NEAR(sum / hydrostatic, 1, 0.05);
  const std::string stats = test::readBytes(dir / "stats.jsonl");
  EXPECT_NE(stats.find("\"porePressureSolver\""), std::string::npos);
}

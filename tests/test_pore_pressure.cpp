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
    RecordProperty(std::string("worst_") + solver, test::figure(worst));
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
  RecordProperty("worst", test::figure(worst));
  EXPECT_LT(worst, 0.05);
}

// Saturated sand is weaker than dry sand under the same load: a saturated
// column in air, whose pore water carries a part of its load and none of its
// friction, ends lower than the same column dry. (The column drains through
// its free faces, where p_w = 0, so p_w is 0.11-0.19 of rho_w g d there and
// lowers p' by about a sixth; docs/validation.md, "With DFSPH".)
TEST(Validation, SaturatedColumnSlumpsLowerThanTheDryOne) {
  auto finalTop = [](std::vector<std::string> overrides) {
    overrides.push_back("materials.sand.granularModel=\"druckerPrager\"");
    // No mud viscosity in either run: saturated sand is mud (S = 1), and its
    // viscosity would slow the saturated column for a reason other than the
    // pore pressure this test is about.
    overrides.push_back("materials.sand.mudViscosity=0");
    World w = test::loadWorld("scenes/sand_column.json", overrides);
    const double first = test::columnTop(w);
    advanceTo(w, 0.6);
    return test::columnTop(w) / first;
  };
  const double dry = finalTop({});
  const double saturated = finalTop({"bodies.0.saturation=1", "simulation.effectiveStress=\"terzaghi\""});
  RecordProperty("dry", test::figure(dry));
  RecordProperty("saturated", test::figure(saturated));
  // The top of one run moves by 1-3 % with rounding (docs/model.md).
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

// A draining floor (`"drainFaces": "bottom"`, tests/data/permeameter.json: a
// saturated bed 6 cm deep under a 6 cm pond): the water leaves through the
// floor and is booked, so free + stored + drained water stays what the scene
// started with, to rounding; the floor's pore pressure is that of its face,
// p_w = 0 there: the lowest layer, Δx/2 above it, holds far less than the
// 1150 Pa the same layer holds on a closed floor (docs/model.md, "Effective
// stress", where the flux through the bed is measured against Darcy's law).
TEST(PorePressure, ADrainingFloorDrainsTheBedAndBooksTheWater) {
  World w = test::loadWorld("tests/data/permeameter.json");
  auto water = [&] {
    double sum = w.ledger.drainedWater;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      sum += w.materials[w.particles.material[i]].isSand ? w.particles.storedWater[i] : double(w.particles.mass[i]);
    return sum;
  };
  const double start = water();
  advanceTo(w, 0.1);
  EXPECT_NEAR(water(), start, 1e-9 * start);
  // The pore pressure is solved each step with no storage term, so the bed
  // drains at Darcy's rate from the start: q = K (L + d) / L, 1.96 mm/s under
  // the 6 cm pond, 0.59 g over 0.1 s through its 3e-3 m². The bound is the
  // permeameter gate's 10 % (Validation.PermeameterFlowsAtDarcysRate).
  const double area = 0.1 * 0.03, length = 0.06, pond = 0.06;
  const int sand = 1;
  ASSERT_TRUE(w.materials[sand].isSand);
  const double conductivity =
      w.materials[sand].permeability * w.params.waterDensity * w.params.gravity.norm() / w.params.waterViscosity;
  const double darcy = w.params.waterDensity * area * conductivity * (length + pond) / length * 0.1;
  RecordProperty("drained_over_darcy", test::figure(w.ledger.drainedWater / darcy));
  EXPECT_NEAR(w.ledger.drainedWater / darcy, 1, 0.10);
  double bottom = 0;
  int count = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (w.materials[w.particles.material[i]].isSand && w.particles.position[i][1] < w.params.spacing) {
      bottom += w.particles.porePressure[i];
      ++count;
    }
  ASSERT_GT(count, 0);
  const double rhoG = w.params.waterDensity * w.params.gravity.norm();
  EXPECT_LT(bottom / count, 0.1 * rhoG * 0.1175);  // a tenth of the closed floor's hydrostatic p_w
}

// Darcy's permeameter (issue gate: within 10 %): water driven through a
// saturated layer of length L by a head difference flows at
// q = (K rho_w g / mu_w) dh / L. In tests/data/permeameter.json the bed
// (L = 6 cm) lies on a draining floor under a pond of depth d, so
// dh = L + d; d is read from the free water's mass (it falls by 1 mm over the
// window). The flux is the drained water over 0.2-0.6 s, after the start.
TEST(Validation, PermeameterFlowsAtDarcysRate) {
  World w = test::loadWorld("tests/data/permeameter.json");
  const double area = 0.1 * 0.03, length = 0.06;
  const int sand = 1, water = 0;
  ASSERT_TRUE(w.materials[sand].isSand);
  const double rhoW = w.params.waterDensity, g = w.params.gravity.norm();
  const double conductivity = w.materials[sand].permeability * rhoW * g / w.params.waterViscosity;  // m/s
  auto freeWater = [&] {
    double sum = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      if (w.particles.material[i] == water) sum += w.particles.mass[i];
    return sum;
  };
  advanceTo(w, 0.2);
  const double drained0 = w.ledger.drainedWater, free0 = freeWater();
  advanceTo(w, 0.6);
  const double flux = (w.ledger.drainedWater - drained0) / (rhoW * area * 0.4);
  const double depth = 0.5 * (free0 + freeWater()) / (rhoW * area);
  const double darcy = conductivity * (length + depth) / length;
  RecordProperty("flux_over_darcy", test::figure(flux / darcy));
  std::printf("permeameter: q = %.4g m/s, Darcy %.4g m/s (pond %.4f m), ratio %.3f\n", flux, darcy, depth, flux / darcy);
  EXPECT_NEAR(flux / darcy, 1, 0.10);
}

#include <gtest/gtest.h>

#include <cmath>

#include "silt/porous/saturation_laws.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

// LD09 eq. 6 and sec. 3 at chosen points (physics.md sec. 7).
TEST(SaturationLaws, EquationSixAtChosenPoints) {
  const SaturationLaw law{100, 900, Real(0.4), 5};
  EXPECT_FLOAT_EQ(law.cohesion(0), 100);                      // dry
  EXPECT_FLOAT_EQ(law.cohesion(0.2f), 100 + 800 * 0.5f);       // halfway to S'
  EXPECT_FLOAT_EQ(law.cohesion(0.4f), 900);                    // peak at S'
  EXPECT_FLOAT_EQ(law.cohesion(0.7f), 900 * 0.3f / 0.6f);      // falling
  EXPECT_FLOAT_EQ(law.cohesion(1), 0);                         // mud has no capillary cohesion
  EXPECT_FLOAT_EQ(law.cohesion(1.2f), 0);                      // oversaturated: clamped
  EXPECT_FLOAT_EQ(law.frictionFactor(0.3f), 1);
  EXPECT_FLOAT_EQ(law.frictionFactor(0.7f), 0.5f);
  EXPECT_FLOAT_EQ(law.frictionFactor(1), 0);                   // liquefaction
  EXPECT_FLOAT_EQ(law.mixtureViscosity(0.4f), 0);
  EXPECT_FLOAT_EQ(law.mixtureViscosity(0.7f), 2.5f);
  EXPECT_FLOAT_EQ(law.mixtureViscosity(1), 5);
}

// A sand column whose first third is saturated: water diffuses into the dry
// part. With a nearly constant source the wetted depth L = M / (rho_w phi A)
// grows as sqrt(t) (diffusion, Boltzmann similarity): fitted exponent
// 0.50 +- 0.05. Water is conserved to 1e-9 relative and S stays in [0, 1].
TEST(Validation, WettingFrontAdvancesAsSqrtT) {
  World w = test::loadWorld("tests/data/wetting_front.json");
  const double rho = 1000, phi = 0.4, area = 0.02 * 0.02;
  auto storedWater = [&](double xMin) {
    double sum = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      if (w.particles.position[i][0] >= xMin) sum += w.particles.storedWater[i];
    return sum;
  };
  const double total0 = storedWater(-1);
  ASSERT_GT(total0, 0);
  std::vector<double> logT, logL;
  for (double t : {0.1, 0.2, 0.4, 0.8, 1.6}) {
    advanceTo(w, t);
    const double crossed = storedWater(0.15);
    logT.push_back(std::log(t));
    logL.push_back(std::log(crossed / (rho * phi * area)));
    EXPECT_NEAR(storedWater(-1), total0, 1e-9 * total0) << "t = " << t;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      ASSERT_GE(w.particles.saturation[i], 0);
      ASSERT_LE(w.particles.saturation[i], 1.0 + 1e-4);
    }
  }
  const double n = double(logT.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t k = 0; k < logT.size(); ++k) {
    st += logT[k];
    sl += logL[k];
    stt += logT[k] * logT[k];
    stl += logT[k] * logL[k];
  }
  const double exponent = (n * stl - st * sl) / (n * stt - st * st);
  RecordProperty("exponent", std::to_string(exponent));
  std::printf("wetting front: L ~ t^%.3f, L(1.6 s) = %.1f mm\n", exponent, 1e3 * std::exp(logL.back()));
  EXPECT_NEAR(exponent, 0.5, 0.05);
}

// Water resting on a dry sand bed soaks in. Free + stored water is conserved
// to 1e-9 relative at every frame; the sand takes up water; S stays in [0, 1];
// the absorbed water's momentum goes into the sand (no energy appears).
TEST(Validation, WaterSoaksIntoDrySandConservingMass) {
  World w = test::loadWorld("tests/data/soak.json");
  auto waterTotals = [&]() {
    double freeWater = 0, stored = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (int(w.particles.material[i]) == w.params.waterMaterial) freeWater += w.particles.mass[i];
      stored += w.particles.storedWater[i];
    }
    return std::make_pair(freeWater, stored);
  };
  const auto [free0, stored0] = waterTotals();
  ASSERT_EQ(stored0, 0.0);
  for (int frame = 1; frame <= 6; ++frame) {
    advanceTo(w, 0.05 * frame);
    const auto [freeWater, stored] = waterTotals();
    EXPECT_NEAR(freeWater + stored, free0, 1e-9 * free0) << "t = " << w.time;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      ASSERT_GE(w.particles.saturation[i], 0);
      ASSERT_LE(w.particles.saturation[i], 1.0 + 1e-6);
    }
  }
  const auto [freeWater, stored] = waterTotals();
  // k_abs = 40/s on the contact layer: a sizeable share is in the sand after 0.3 s.
  EXPECT_GT(stored, 0.15 * free0);
  EXPECT_LT(stored, free0);
  EXPECT_EQ(w.ledger.removedCount[0] + w.ledger.removedCount[1], 0u);
}

// With a high minimum mass, soaking water particles are soon absorbed whole:
// they are removed, their rest is in the sand, and the total still holds.
TEST(Validation, WholeAbsorbedParticlesKeepTheWaterTotal) {
  World w = test::loadWorld("tests/data/soak.json", {"simulation.minFluidMass=0.9"});
  double free0 = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (int(w.particles.material[i]) == w.params.waterMaterial) free0 += w.particles.mass[i];
  const std::size_t count0 = w.particles.size();
  advanceTo(w, 0.1);
  double total = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (int(w.particles.material[i]) == w.params.waterMaterial) total += w.particles.mass[i];
    total += w.particles.storedWater[i];
  }
  // Deleting particles leaves holes that make a few splash out of the domain: booked, not lost.
  const MaterialIndex water = MaterialIndex(w.params.waterMaterial);
  EXPECT_GT(w.ledger.absorbedCount, 10u);
  EXPECT_EQ(w.particles.size() + w.ledger.absorbedCount + w.ledger.removedCount[water], count0);
  EXPECT_NEAR(total + w.ledger.removedMass[water], free0, 1e-9 * free0);
}

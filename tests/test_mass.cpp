#include <gtest/gtest.h>

#include <cmath>

#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {
double totalMass(const World& w, MaterialIndex m) {
  double sum = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (w.particles.material[i] == m) sum += w.particles.mass[i];
  return sum;
}
}  // namespace

// A jet pours into a tank that is too short in the domain, so water also
// leaves: the mass now equals initial + emitted - removed, to rounding, and
// the jet delivers its nominal volume flux rho pi R^2 v.
TEST(MassBalance, JetAndDomainRemovalAreAccountedFor) {
  World w = test::loadWorld("scenes/pour.json",
                            {"simulation.particleSpacing=0.008", "domain.min=[0.04,-0.02,-0.02]",
                             "emitters.0.end=0.4"});
  advanceTo(w, 0.5);
  const MassLedger& l = w.ledger;
  EXPECT_GT(l.emittedCount[0], 100u);
  EXPECT_GT(l.removedCount[0], 0u) << "the cut domain must remove some water";
  const double expected = l.initialMass[0] + l.emittedMass[0] - l.removedMass[0];
  EXPECT_NEAR(totalMass(w, 0), expected, 1e-9 * expected);
  EXPECT_EQ(w.particles.size() + l.removedCount[0], l.emittedCount[0]);
  // Delivered volume over 0.4 s against pi R^2 v t; the lattice disk of
  // radius 0.012 at spacing 0.008 holds 9 cells of dx^2 (0.576 cm^2) versus
  // pi R^2 = 4.52 cm^2, so compare with the disk's lattice area.
  const std::size_t layerCount = w.emitters[0].pattern.size();
  const double flux = layerCount * 0.008 * 0.008 * 1.0 * 1000.0;  // kg/s at v = 1 m/s
  EXPECT_NEAR(l.emittedMass[0], flux * 0.4, flux * 0.008 / 1.0 * 1.01);  // within one layer
}

namespace {
World rainWorld(int seed) {
  OrderedJson scene = OrderedJson::parse(R"({
    "simulation": { "particleSpacing": 0.004, "endTime": 0.2 },
    "domain": { "min": [0, 0, 0], "max": [0.2, 0.3, 0.2] },
    "materials": { "water": { "density": 1000 } },
    "emitters": [ { "material": "water", "type": "rain", "rate": 50, "dropRadius": 0.004,
                    "box": { "min": [0.02, 0.2, 0.02], "max": [0.18, 0.25, 0.18] }, "start": 0, "end": 1 } ],
    "boundaries": [ { "box": { "min": [0, 0, 0], "max": [0.2, 0.3, 0.2] }, "open": "top" } ] })");
  scene["simulation"]["seed"] = seed;
  return buildWorld(parseScene(scene, "rain-test"));
}
}  // namespace

TEST(MassBalance, RainDropsFollowTheRateAndSeed) {
  World a = rainWorld(3), b = rainWorld(3), c = rainWorld(4);
  for (World* w : {&a, &b, &c}) advanceTo(*w, 0.2);
  const std::size_t perDrop = a.emitters[0].pattern.size();
  EXPECT_GE(perDrop, 7u);  // a drop of radius dx is a small cluster, not one particle
  const double drops = double(a.ledger.emittedCount[0]) / double(perDrop);
  EXPECT_GE(drops, 9.0);  // 50 drops/s for 0.2 s, the last one may fall on the next step
  EXPECT_LE(drops, 10.0);
  EXPECT_EQ(a.particles.position, b.particles.position);  // same seed, same rain
  EXPECT_NE(a.particles.position, c.particles.position);  // another seed, other drops
  EXPECT_NEAR(totalMass(a, 0), a.ledger.emittedMass[0] - a.ledger.removedMass[0], 1e-9);
}

// Two jets whose nozzle disks overlap (the second shifted by half its radius):
// where the first has placed a particle the second must not place another,
// since a pair closer than 0.75 dx meets a Tait pressure of (rho/rho_0)^7.
// The refused places are booked (blockedCount), and the mass ledger holds.
TEST(MassBalance, OverlappingJetsNeverStackParticles) {
  OrderedJson scene = OrderedJson::parse(R"({
    "simulation": { "particleSpacing": 0.005, "endTime": 0.1 },
    "domain": { "min": [-0.1, 0, -0.1], "max": [0.1, 0.3, 0.1] },
    "materials": { "water": { "density": 1000 } },
    "emitters": [ { "material": "water", "type": "jet", "center": [0, 0.2, 0], "direction": [0, -1, 0],
                    "radius": 0.02, "speed": 1 },
                  { "material": "water", "type": "jet", "center": [0.01, 0.2, 0], "direction": [0, -1, 0],
                    "radius": 0.02, "speed": 1 } ],
    "boundaries": [ { "box": { "min": [-0.1, 0, -0.1], "max": [0.1, 0.3, 0.1] }, "open": "top" } ] })");
  World w = buildWorld(parseScene(scene, "overlapping-jets"));
  advanceTo(w, 0.1);
  const ParticleStore& ps = w.particles;
  double closest = 1;
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t j = i + 1; j < ps.size(); ++j)
      closest = std::min(closest, double((ps.position[i] - ps.position[j]).norm()));
  EXPECT_GT(closest, 0.5 * 0.005) << "no two particles stacked";
  // Both lattices coincide (the centres are 2 dx apart); two disks of radius
  // R at distance R/2 share 68 % of their area, so that fraction of the
  // second jet's places is refused in each of its 20 layers (0.1 s at 1 m/s).
  const double refusedPerLayer = double(w.ledger.blockedCount[0]) / 20.0;
  const double perLayer = double(w.emitters[1].pattern.size());
  EXPECT_GT(refusedPerLayer, 0.55 * perLayer);
  EXPECT_LT(refusedPerLayer, 0.8 * perLayer);
  EXPECT_EQ(ps.size() + w.ledger.removedCount[0], w.ledger.emittedCount[0]);
  EXPECT_NEAR(totalMass(w, 0), w.ledger.emittedMass[0] - w.ledger.removedMass[0], 1e-9);
}

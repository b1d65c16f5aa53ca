#include <gtest/gtest.h>

#include <cmath>

#include <omp.h>

#include "silt/porous/drag.h"
#include "silt/porous/saturation_laws.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

// LD09 eq. 6 and sec. 3 at chosen points (docs/model.md).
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
  RecordProperty("exponent", test::figure(exponent));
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

// absorptionSpeed u makes k_abs = u / dx: the water taken up per unit of
// contact area then does not depend on the spacing. A water block resting on
// a dry bed, at dx and dx/2: while the bed is far from full (u = 5 cm/s, the
// absorption-limited regime) the sand holds the same water after 0.1 s. With
// a fixed k_abs it would hold about half as much at dx/2 (the soaked layer is
// half as thick); the 10 % gate is for the top sand layer, which at dx/2 holds
// half the water and so fills sooner.
TEST(Validation, AbsorptionSpeedSoaksTheSameAtAnySpacing) {
  auto storedAfter = [](double spacing) {
    World w = test::loadWorld("tests/data/soak_speed.json", {"simulation.particleSpacing=" + std::to_string(spacing)});
    EXPECT_NEAR(w.materials[1].absorptionRate, 0.05 / spacing, 1e-3);
    advanceTo(w, 0.1);
    double stored = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) stored += w.particles.storedWater[i];
    return stored;
  };
  const double coarse = storedAfter(0.005), fine = storedAfter(0.0025);
  RecordProperty("ratio", test::figure(fine / coarse));
  std::printf("stored after 0.1 s: %.4g kg at dx = 5 mm, %.4g kg at 2.5 mm (ratio %.3f)\n", coarse, fine,
              fine / coarse);
  EXPECT_GT(coarse, 0.02 * 0.08);  // it soaks at all: over 2 % of the 0.08 kg block
  EXPECT_NEAR(fine / coarse, 1.0, 0.10);
}

namespace {
// Raises every sand particle of the world to saturation S, its mass with it.
void oversaturate(World& w, double saturation) {
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const MaterialParams& m = w.materials[w.particles.material[i]];
    if (!m.isSand) continue;
    const double target = saturation * w.params.waterDensity * m.porosity * w.params.bulkVolume;
    w.particles.mass[i] += Real(target - w.particles.storedWater[i]);
    w.particles.storedWater[i] = target;
  }
  updateMaterialLaws(w.particles, w.materials, w.params.waterDensity, w.params.bulkVolume);
}
}  // namespace

// One emission pass over an oversaturated block (S = 2) with a sheared
// velocity field: water particles are born outside the sand, the water moved
// equals what the pores lost, no pore is drained below S = 1, and momentum
// is conserved (docs/model.md).
TEST(Emission, ConservesWaterAndMomentumAndBirthsOutsideTheSand) {
  World w = test::loadWorld("tests/data/oversaturated.json");
  oversaturate(w, 2.0);
  ParticleStore& ps = w.particles;
  const SimulationParams& p = w.params;
  for (std::size_t i = 0; i < ps.size(); ++i) ps.velocity[i] = Vec3(0.1f, 2 * ps.position[i][1], -0.05f);
  w.grid.build(ps.position, p.domainMin, p.domainMax - p.domainMin, p.supportRadius);
  findNeighbours(w.grid, ps.position, p.supportRadius, w.fluidNeighbours);
  findNeighbours(w.boundary.grid, ps.position, p.supportRadius, w.boundaryNeighbours);
  auto totals = [&](double& water, Vec3d& momentum) {
    water = 0;
    momentum.setZero();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      water += ps.storedWater[i] + (int(ps.material[i]) == p.waterMaterial ? double(ps.mass[i]) : 0.0);
      momentum += double(ps.mass[i]) * ps.velocity[i].cast<double>();
    }
    for (const Spawn& s : w.emission.spawns) {
      water += s.mass;
      momentum += double(s.mass) * s.velocity.cast<double>();
    }
  };
  double water0, water1;
  Vec3d momentum0, momentum1;
  totals(water0, momentum0);
  const Real waterMass = w.materials[p.waterMaterial].particleMass;
  const EmissionResult result =
      emitWater(ps, w.fluidNeighbours, w.boundary, w.boundaryNeighbours, w.kernel, w.materials,
                {p.waterMaterial, p.waterDensity, p.bulkVolume, p.spacing, waterMass}, {}, w.emission);
  totals(water1, momentum1);
  ASSERT_GT(result.spawned, 0u);
  EXPECT_EQ(result.spawned, w.emission.spawns.size());
  EXPECT_NEAR(result.mass, double(result.spawned) * waterMass, 1e-12);
  EXPECT_NEAR(water1, water0, 1e-12 * water0);
  // Mass moves inside the momentum: the float mass column rounds, so the tolerance is float's.
  EXPECT_LT((momentum1 - momentum0).norm(), 1e-6 * momentum0.norm());
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (w.materials[ps.material[i]].isSand) {
      ASSERT_GE(ps.storedWater[i] / (p.waterDensity * w.materials[ps.material[i]].porosity * p.bulkVolume), 1 - 1e-9);
    }
  for (const Spawn& s : w.emission.spawns) {
    double nearest = 1;
    for (std::size_t i = 0; i < ps.size(); ++i) nearest = std::min(nearest, double((ps.position[i] - s.position).norm()));
    EXPECT_GE(nearest, 0.75 * p.spacing - 1e-7);
    // Not into the walls: x and z inside the container, y above the floor.
    EXPECT_GT(s.position[1], 0.5 * p.spacing);
  }
}

// Over 0.3 s the block at S = 1.3 gives water back through its free
// surface: free plus stored water holds to 1e-9 at every frame, and at least
// a third of the excess leaves (the rest stays under the water it emitted,
// which covers the surface: births need a free place).
TEST(Validation, OversaturatedSandEmitsWaterConservingMass) {
  World w = test::loadWorld("tests/data/oversaturated.json");
  oversaturate(w, 1.3);
  auto water = [&]() {
    double total = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      total += w.particles.storedWater[i] +
               (int(w.particles.material[i]) == w.params.waterMaterial ? double(w.particles.mass[i]) : 0.0);
    return total;
  };
  const double water0 = water();
  for (int frame = 1; frame <= 3; ++frame) {
    advanceTo(w, 0.1 * frame);
    EXPECT_NEAR(water(), water0, 1e-9 * water0) << "t = " << w.time;
  }
  // A third of the excess (0.3 x 0.4 x 640 = 77 particles' worth) at least.
  EXPECT_GT(w.ledger.sandEmittedCount, 25u);
  double meanSaturation = 0;
  std::size_t sand = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    if (w.materials[w.particles.material[i]].isSand) {
      meanSaturation += w.particles.saturation[i];
      ++sand;
    }
  meanSaturation /= double(sand);
  RecordProperty("meanSaturation", test::figure(meanSaturation));
  EXPECT_LT(meanSaturation, 1.2);
  EXPECT_GT(meanSaturation, 0.95) << "emission takes only water above S = 1";
  EXPECT_EQ(w.ledger.removedCount[0] + w.ledger.removedCount[1], 0u);
}

// A light water particle that unsaturated sand absorbs whole in a step is
// also, in that step, the nearest light particle to the birth place of an
// oversaturated neighbour: emission must not top it up, since it is removed
// at the step's end and the top-up would vanish with it. Over the step, free
// plus stored water (plus what left the domain) holds to 1e-12.
TEST(Emission, NeverTopsUpAParticleAbsorbedInTheSameStep) {
  World w = test::loadWorld("tests/data/oversaturated.json");
  oversaturate(w, 1.3);
  ParticleStore& ps = w.particles;
  const SimulationParams& p = w.params;
  const double dx = p.spacing, capacity = p.waterDensity * 0.4 * p.bulkVolume;
  // Only the block's edges are surface candidates (colour < 0.75): the donor is on its top +x edge, the
  // absorber is its neighbour along that edge.
  auto topNearest = [&](double x, double z) {
    std::size_t best = 0;
    double bestScore = 1e9;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double score = std::abs(ps.position[i][0] - x) + std::abs(ps.position[i][2] - z) - 10 * ps.position[i][1];
      if (score < bestScore) bestScore = score, best = i;
    }
    return best;
  };
  const std::size_t donor = topNearest(0.0675, 0.0225), absorber = topNearest(0.0675, 0.0225 + dx);
  ASSERT_NE(donor, absorber);
  ASSERT_NEAR(ps.position[donor][1], ps.position[absorber][1], 1e-6);
  ps.mass[absorber] -= Real(ps.storedWater[absorber] - 0.5 * capacity);
  ps.storedWater[absorber] = 0.5 * capacity;
  updateMaterialLaws(ps, w.materials, p.waterDensity, p.bulkVolume);
  // A water particle at 5 % of a full one (under minFluidMass = 10 %) where the donor gives birth, Δx out
  // along the edge's outward normal (+x+y)/√2.
  const Real fullWater = w.materials[p.waterMaterial].particleMass;
  ps.add(ps.position[donor] + Real(dx / std::sqrt(2.0)) * Vec3(1, 1, 0), Vec3::Zero(), Real(0.05) * fullWater,
         MaterialIndex(p.waterMaterial));
  auto water = [&]() {
    double total = w.ledger.removedMass[p.waterMaterial];
    for (std::size_t i = 0; i < ps.size(); ++i)
      total += ps.storedWater[i] + (int(ps.material[i]) == p.waterMaterial ? double(ps.mass[i]) : 0.0);
    return total;
  };
  const double before = water();
  step(w, chooseTimeStep(w));
  EXPECT_EQ(w.ledger.absorbedCount, 1u) << "the light particle is absorbed whole";
  // Before the fix the donor topped it up (sandMergedCount 1) and the water total fell by 95 % of a particle.
  EXPECT_EQ(w.ledger.sandMergedCount, 0u) << "the only light particle is leaving";
  EXPECT_NEAR(water(), before, 1e-12 * before);
}

// One water particle beside one sand particle: the water relaxes towards the
// sand as exp(-gamma dt), gamma = V_s W beta / rho_w, with beta the
// Darcy-Forchheimer coefficient written out here, mu/K + c_F rho phi |u| /
// sqrt(K), c_F = 1.75 / sqrt(150 phi^3) (Ergun); the sand gains what the
// water loses.
TEST(Drag, APairExchangesMomentumAtTheDarcyForchheimerRate) {
  World w = test::loadWorld("scenes/first_run.json", {"simulation.interphaseDrag=\"darcyForchheimer\""});
  const std::size_t water = 0, sand = 1;
  MaterialIndex waterMaterial = 0, sandMaterialIndex = 0;
  for (std::size_t k = 0; k < w.materials.size(); ++k)
    (w.materials[k].isSand ? sandMaterialIndex : waterMaterial) = MaterialIndex(k);
  const Real dx = w.params.spacing;
  ParticleStore two;
  two.add(Vec3(0, 0, 0), Vec3(Real(0.02), 0, 0), w.materials[waterMaterial].particleMass, waterMaterial);
  two.add(Vec3(Real(0.6) * dx, 0, 0), Vec3::Zero(), w.materials[sandMaterialIndex].particleMass, sandMaterialIndex);
  two.density[water] = w.materials[waterMaterial].restDensity;
  two.density[sand] = w.materials[sandMaterialIndex].restDensity;
  NeighbourLists lists;
  lists.offset = {0, 2, 4};
  lists.index = {0, 1, 0, 1};
  const Real dt = Real(1e-5);
  const MaterialParams& sandMaterial = w.materials[two.material[sand]];
  const double phi = sandMaterial.porosity, K = sandMaterial.permeability;
  const double mu = w.params.waterViscosity, rhoW = w.params.waterDensity;
  const double beta = mu / K + 1.75 / std::sqrt(150 * phi * phi * phi) * rhoW * phi * 0.02 / std::sqrt(K);
  const double sandVolume = double(two.mass[sand]) / double(two.density[sand]);
  const double gamma = sandVolume * double(w.kernel.value(Real(0.6) * dx)) * beta / double(two.density[water]);
  DragScratch scratch;
  applyInterphaseDrag(two, lists, w.kernel, w.materials, w.params.waterDensity, w.params.waterViscosity, dt, scratch);
  EXPECT_NEAR(double(two.velocity[water][0]), 0.02 * std::exp(-gamma * dt), 0.02 * 1e-5);
  EXPECT_LT(double(two.velocity[water][0]), 0.02 * 0.999);  // it did slow down
  const double lost = double(two.mass[water]) * (0.02 - double(two.velocity[water][0]));
  EXPECT_NEAR(double(two.mass[sand]) * double(two.velocity[sand][0]), lost, 1e-5 * lost);
  EXPECT_EQ(two.velocity[water][1], 0);
}

namespace {

// A lattice patch for the bed-shear tests: kSide x kSide columns of Delta x,
// kLayers layers of sand at rest under kLayers of water moving at
// waterVelocity (the bed's top face at y = 0), at rest density, with its
// neighbour lists. The sand's friction coefficient is set to 1, so that an
// entrained grain shows as 0.
struct BedPatch {
  ParticleStore particles;
  NeighbourLists lists;
  MaterialIndex water = 0, sand = 0;
};
BedPatch bedPatch(const World& w, int side, int layers, const Vec3& waterVelocity) {
  BedPatch patch;
  for (std::size_t k = 0; k < w.materials.size(); ++k)
    (w.materials[k].isSand ? patch.sand : patch.water) = MaterialIndex(k);
  const Real dx = w.params.spacing;
  ParticleStore& ps = patch.particles;
  for (int layer = -layers; layer < layers; ++layer)
    for (int ix = 0; ix < side; ++ix)
      for (int iz = 0; iz < side; ++iz) {
        const MaterialIndex material = layer < 0 ? patch.sand : patch.water;
        ps.add(Vec3((ix + Real(0.5)) * dx, (layer + Real(0.5)) * dx, (iz + Real(0.5)) * dx),
               layer < 0 ? Vec3::Zero() : waterVelocity, w.materials[material].particleMass, material);
        ps.density.back() = w.materials[material].restDensity;
        ps.frictionCoefficient.back() = layer < 0 ? Real(1) : Real(0);
      }
  UniformGrid grid;
  grid.build(ps.position, Vec3(-dx, -(layers + 1) * dx, -dx), Vec3::Constant((side + 2) * dx), w.params.supportRadius);
  findNeighbours(grid, ps.position, w.params.supportRadius, patch.lists);
  return patch;
}

}  // namespace

// Water sliding at U over a sand bed at rest loses momentum at the skin
// friction law tau_b = rho_w C_f U^2: over the bed's interior (two kernel
// radii from the patch's edges) the force per unit of bed area is that within
// 10 % (the share of the area, A_i = 2 V_i |n_i|, is the kernel sum's
// estimate). The sand gains what the water loses (momentum kept to rounding),
// and water moving straight at the bed feels none of it.
TEST(Drag, BedShearSlowsWaterOverABedAtTheSkinFrictionLaw) {
  World w = test::loadWorld("scenes/first_run.json", {"simulation.interphaseDrag=\"bedShear\""});
  const Real dx = w.params.spacing;
  constexpr int kSide = 24, kLayers = 4, kEdge = 4;  // kEdge columns = 2 h_s, h_s = 2 dx
  const double U = 0.5, dt = 1e-4;
  const BedPatch patch = bedPatch(w, kSide, kLayers, Vec3(Real(U), 0, 0));
  const ParticleStore& ps = patch.particles;
  const NeighbourLists& lists = patch.lists;
  const MaterialIndex sandMaterial = patch.sand;
  auto interior = [&](std::size_t i) {
    const double x = double(ps.position[i][0] / dx), z = double(ps.position[i][2] / dx);
    return x > kEdge && x < kSide - kEdge && z > kEdge && z < kSide - kEdge;
  };
  auto momentum = [](const ParticleStore& s) {
    Vec3d sum = Vec3d::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) sum += double(s.mass[i]) * s.velocity[i].cast<double>();
    return sum;
  };
  const Vec3d before = momentum(ps);
  ParticleStore moved = ps;
  DragScratch scratch;
  applyBedShear(moved, lists, w.kernel, w.materials, w.params.waterDensity, w.params.waterViscosity,
                w.params.gravity.norm(), Real(dt), scratch);

  double force = 0, waterLost = 0, sandGained = 0, scale = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double change = double(moved.mass[i]) * double(moved.velocity[i][0] - ps.velocity[i][0]);
    const bool sand = w.materials[ps.material[i]].isSand;
    // The water's loss as the stage booked it (its velocity's change carries
    // the float rounding of v ~ U, 1e-4 of a change this small).
    if (sand) sandGained += change;
    else waterLost -= double(scratch.momentumChange[i][0]);
    if (!sand && interior(i)) force -= change / dt;
    scale += double(ps.mass[i]) * U;
  }
  const double area = std::pow(double(kSide - 2 * kEdge) * double(dx), 2);
  const double expected = double(w.params.waterDensity) * double(w.materials[sandMaterial].bedFriction) * U * U;
  RecordProperty("stressOverLaw", test::figure(force / area / expected));
  EXPECT_NEAR(force / area, expected, 0.1 * expected);
  EXPECT_GT(waterLost, 0);
  EXPECT_NEAR(sandGained, waterLost, 1e-5 * waterLost);
  EXPECT_LT((momentum(moved) - before).norm(), 1e-6 * scale);

  // Straight at the bed: no tangential velocity in the interior, no friction there.
  const ParticleStore falling = bedPatch(w, kSide, kLayers, Vec3(0, Real(-U), 0)).particles;
  ParticleStore fallen = falling;
  applyBedShear(fallen, lists, w.kernel, w.materials, w.params.waterDensity, w.params.waterViscosity,
                w.params.gravity.norm(), Real(dt), scratch);
  for (std::size_t i = 0; i < falling.size(); ++i) {
    if (interior(i)) {
      EXPECT_LT(double((fallen.velocity[i] - falling.velocity[i]).norm()), 1e-3 * U * 1e-3) << i;
    }
  }
}

// Shields' threshold (Soulsby & Whitehouse 1997) for the first run's sand
// (quartz grains, rho_g = 1600 / 0.6 kg/m^3, d = 0.5 mm, in water at 1e-6 m^2/s):
// D* = 12.7, theta_c = 0.031, tau_c = 0.25 Pa, within the Shields diagram's
// spread for medium sand (0.2-0.35 Pa). In the patch of the test above, a
// flow at 0.5 m/s (tau_b = 0.75 Pa) entrains the top layer of the bed and
// nothing under it; at 0.2 m/s (0.12 Pa) nothing.
TEST(Drag, BedShearEntrainsTheTopGrainsAboveShieldsThreshold) {
  World w = test::loadWorld("scenes/first_run.json", {"simulation.interphaseDrag=\"bedShear\""});
  MaterialIndex waterMaterial = 0, sandMaterial = 0;
  for (std::size_t k = 0; k < w.materials.size(); ++k)
    (w.materials[k].isSand ? sandMaterial : waterMaterial) = MaterialIndex(k);
  const MaterialParams& sand = w.materials[sandMaterial];
  const double nu = 1e-6, rhoW = 1000, g = 9.81, d = double(sand.grainDiameter);
  ASSERT_NEAR(d, 5e-4, 1e-9);
  const double grain = double(sand.restDensity) / (1 - double(sand.porosity));
  const double dStar = d * std::cbrt(g * (grain / rhoW - 1) / (nu * nu));
  const double theta = 0.30 / (1 + 1.2 * dStar) + 0.055 * (1 - std::exp(-0.020 * dStar));
  const double critical = double(criticalBedStress(sand, Real(rhoW), Real(nu * rhoW), Real(g)));
  EXPECT_NEAR(critical, theta * (grain - rhoW) * g * d, 1e-5 * critical);
  EXPECT_GT(critical, 0.2);
  EXPECT_LT(critical, 0.35);
  RecordProperty("criticalStress", test::figure(critical));

  const Real dx = w.params.spacing;
  constexpr int kSide = 16, kLayers = 4;
  for (const double U : {0.5, 0.2}) {
    BedPatch patch = bedPatch(w, kSide, kLayers, Vec3(Real(U), 0, 0));
    ParticleStore& ps = patch.particles;
    DragScratch scratch;
    applyBedShear(ps, patch.lists, w.kernel, w.materials, Real(rhoW), Real(nu * rhoW), Real(g), Real(1e-4), scratch);
    std::size_t topEntrained = 0, deeperEntrained = 0, top = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.material[i] != sandMaterial) continue;
      const bool isTop = ps.position[i][1] > -dx;
      top += isTop;
      (isTop ? topEntrained : deeperEntrained) += ps.frictionCoefficient[i] == 0;
    }
    RecordProperty(U > 0.3 ? "topEntrainedFast" : "topEntrainedSlow", int(topEntrained));
    EXPECT_EQ(deeperEntrained, 0u) << U;
    EXPECT_EQ(scratch.entrained, topEntrained) << U;
    if (U > 0.3) EXPECT_EQ(topEntrained, top) << "every top grain under 0.75 Pa";
    else EXPECT_EQ(topEntrained, 0u) << "none under 0.12 Pa";
  }
}

// In a real scene (the first run's wave on its bed and castle, with the drag
// on), the exchange conserves the momentum of water and sand to rounding, and
// is the same with one and two threads.
TEST(Drag, ConservesMomentumAndIsTheSameWithOneAndTwoThreads) {
  // Coarsened (8 mm): the drag laws act pair by pair, so the test needs the wave
  // on the bed, not the scene's resolution.
  World w = test::loadWorld("scenes/first_run.json",
                            {"simulation.interphaseDrag=\"darcyForchheimer\"", "simulation.particleSpacing=0.008"});
  advanceTo(w, 0.15);  // the wave is on the bed
  auto momentum = [&](const ParticleStore& s) {
    Vec3d sum = Vec3d::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) sum += double(s.mass[i]) * s.velocity[i].cast<double>();
    return sum;
  };
  // Both laws on the same state.
  for (const bool bedShear : {false, true}) {
    ParticleStore ps = w.particles;
    double scale = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) scale += double(ps.mass[i]) * ps.velocity[i].cast<double>().norm();
    const Vec3d before = momentum(ps);
    ParticleStore copy = ps;
    DragScratch scratch;
    const Real dt = Real(1e-3);
    auto apply = [&](ParticleStore& s) {
      if (bedShear)
        applyBedShear(s, w.fluidNeighbours, w.kernel, w.materials, w.params.waterDensity, w.params.waterViscosity,
                      w.params.gravity.norm(), dt, scratch);
      else
        applyInterphaseDrag(s, w.fluidNeighbours, w.kernel, w.materials, w.params.waterDensity,
                            w.params.waterViscosity, dt, scratch);
    };
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    apply(copy);
    omp_set_num_threads(2);
    apply(ps);
    omp_set_num_threads(threads);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      ASSERT_EQ(ps.velocity[i], copy.velocity[i]) << bedShear;
      ASSERT_EQ(ps.frictionCoefficient[i], copy.frictionCoefficient[i]) << bedShear;
    }
    const Vec3d after = momentum(ps);
    EXPECT_LT((after - before).norm(), 1e-6 * scale) << bedShear;
    // It acted: some water was slowed against the sand.
    double exchanged = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (!w.materials[ps.material[i]].isSand && scratch.weightSum[i] > 0)
        exchanged += double(scratch.momentumChange[i].norm());
    RecordProperty(bedShear ? "exchangedBedShear" : "exchanged", test::figure(exchanged / scale));
    // (The skin friction acts on the bed's tangential flow alone, over one
    // layer: four orders of magnitude under the pore drag here.)
    EXPECT_GT(exchanged, (bedShear ? 1e-7 : 1e-3) * scale) << bedShear;
  }
}

// Bed load. Water 3 cm deep released at 0.8 m/s over a flat bed 1.5 cm deep
// (tests/data/bed_channel.json: a 60 cm channel, a 2 cm slice whose side faces
// slip, absorption off so the bed stays as it is), with `bedShear`. Every 10 ms
// from 0.05 s to 0.25 s, over the middle third of the channel: the sand's
// volume flux per unit width, q = (1 - phi) sum V u_x / (L W), against
// Meyer-Peter & Mueller (1948), q = 8 (theta - theta_c)^1.5 sqrt((s - 1) g d^3),
// with theta from the skin friction of the model's own near-bed water
// (its first layer over the bed). Bed-load laws fitted to the same flume data
// differ by a factor of 2 (Wong & Parker 2006 refit MPM's data with half its
// coefficient), so the gate is the mean flux within a factor 2 of MPM's, for
// both granular models. Without the bed shear no sand moves (the flux is under
// a hundredth of MPM's).
TEST(Validation, BedShearCarriesSandAtTheBedLoadRate) {
  for (const char* law : {"bedShear", "none"})
    for (const char* model : {"ld09", "druckerPrager"}) {
      if (std::string(law) == "none" && std::string(model) == "druckerPrager") continue;
      World w = test::loadWorld("tests/data/bed_channel.json",
                                {std::string("simulation.interphaseDrag=\"") + law + "\"",
                                 std::string("materials.sand.granularModel=\"") + model + "\""});
      MaterialIndex sandMaterial = 0;
      for (std::size_t k = 0; k < w.materials.size(); ++k)
        if (w.materials[k].isSand) sandMaterial = MaterialIndex(k);
      const MaterialParams& sand = w.materials[sandMaterial];
      const double dx = double(w.params.spacing), width = 0.02, length = 0.2, bedTop = 0.015;
      const double phi = double(sand.porosity), rhoW = double(w.params.waterDensity), g = 9.81;
      const double d = double(sand.grainDiameter), s = double(sand.restDensity) / (1 - phi) / rhoW;
      const double critical = double(criticalBedStress(sand, w.params.waterDensity, w.params.waterViscosity, Real(g)));
      double modelFlux = 0, lawFlux = 0;
      int samples = 0;
      for (double t = 0.05; t <= 0.25 + 1e-9; t += 0.01) {
        advanceTo(w, t);
        const ParticleStore& ps = w.particles;
        double sandSum = 0, waterSpeed = 0;
        int water = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
          const double x = double(ps.position[i][0]), y = double(ps.position[i][1]);
          if (x < 0.2 || x > 0.2 + length) continue;
          if (w.materials[ps.material[i]].isSand) {
            sandSum += double(ps.velocity[i][0]);
          } else if (y < bedTop + dx) {
            waterSpeed += double(ps.velocity[i][0]);
            ++water;
          }
        }
        ASSERT_GT(water, 0);
        waterSpeed /= water;
        const double stress = rhoW * double(sand.bedFriction) * waterSpeed * waterSpeed;
        const double excess = std::max(0.0, (stress - critical) / ((s - 1) * rhoW * g * d));  // theta - theta_c
        lawFlux += 8 * std::pow(excess, 1.5) * std::sqrt((s - 1) * g * d * d * d);
        modelFlux += (1 - phi) * sandSum * dx * dx * dx / (length * width);
        ++samples;
      }
      modelFlux /= samples;
      lawFlux /= samples;
      const std::string name = std::string(law) + "_" + model;
      RecordProperty(name + "_fluxOverMPM", test::figure(modelFlux / lawFlux));
      ASSERT_GT(lawFlux, 0) << "the flow is over Shields' threshold";
      if (std::string(law) == "bedShear") {
        EXPECT_GT(modelFlux, 0.5 * lawFlux) << name;
        EXPECT_LT(modelFlux, 2.0 * lawFlux) << name;
      } else {
        EXPECT_LT(std::abs(modelFlux), 0.01 * lawFlux) << name;
      }
    }
}

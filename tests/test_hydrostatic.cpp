// Hydrostatic tank (validation.md sec. 5.1): after settling, p = rho_0 g d
// below the top two smoothing lengths, density error under 1 %, no leak.
// The column starts at p = 0 and rings acoustically (period 4H/c, about
// 0.05 s); by t = 1 s the net wall force swings by only +-2 % of the weight.
// The settled pressure is the mean over 200 samples every 5 ms in
// t = 1.0 .. 2.0 s, about twenty acoustic periods, so the ringing averages
// out instead of aliasing into the sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "silt/fluid/density.h"
#include "silt/fluid/non_pressure_forces.h"
#include "silt/fluid/wcsph.h"
#include "silt/fluid/tait.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {
// Runs the tank and checks every lattice layer deeper than minDepthInH
// smoothing lengths. The depth of a layer is the weight of the water above it:
// particles are tracked by id to their initial lattice layer, and a layer
// with n layers above it carries p = rho_0 g (n + 1/2) dx (equal masses per
// layer), whatever the column's compression and surface ripples.
void checkHydrostaticTank(double minDepthInH) {
  World w = test::loadWorld("scenes/hydrostatic.json");
  const std::size_t initial = w.particles.size();
  const double dx = w.params.spacing, h = w.params.smoothingLength, g = 9.81, rho0 = 1000;
  const double initialTop = 0.3;  // the body box's top: the lattice fills [0, 0.3] exactly
  std::vector<int> layerOf(initial);
  const int layerCount = int(std::lround(initialTop / dx));
  for (std::size_t i = 0; i < initial; ++i)
    layerOf[w.particles.id[i]] = int(std::floor(w.particles.position[i][1] / dx));
  std::vector<double> pressureSum(layerCount, 0);
  std::vector<int> count(layerCount, 0);
  double densityError = 0;
  std::size_t samples = 0;
  for (int sample = 1; sample <= 200; ++sample) {
    advanceTo(w, 1.0 + 0.005 * sample);
    ASSERT_EQ(w.particles.size(), initial);
    const ParticleStore& ps = w.particles;
    // No particle outside the tank walls [0, 0.2] x [0, 0.4] x [0, 0.1].
    for (const auto& x : ps.position) {
      ASSERT_TRUE(x[0] >= 0 && x[0] <= 0.2 && x[1] >= 0 && x[2] >= 0 && x[2] <= 0.1) << x.transpose();
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
      densityError += std::abs(ps.density[i] / rho0 - 1);
      ++samples;
      const int layer = layerOf[ps.id[i]];
      pressureSum[layer] += ps.pressure[i];
      ++count[layer];
    }
  }
  EXPECT_EQ(w.ledger.removedCount[0], 0u);
  double worst = 0;
  int checked = 0;
  for (int k = 0; k < layerCount; ++k) {
    const double depth = (layerCount - k - 0.5) * dx;  // water above, at rest density
    if (depth < minDepthInH * h) continue;
    ASSERT_GT(count[k], 0);
    const double expected = rho0 * g * depth, measured = pressureSum[k] / count[k];
    EXPECT_NEAR(measured, expected, 0.03 * expected) << "layer " << k << " at depth " << depth << " m";
    worst = std::max(worst, std::abs(measured / expected - 1));
    ++checked;
  }
  std::printf("hydrostatic: worst layer error %.2f %% over %d layers\n", 100 * worst, checked);
  EXPECT_LT(densityError / samples, 0.01);
}
}  // namespace

// The issue's region: every layer deeper than 2 h within 3 %.
TEST(Validation, HydrostaticTankSettlesToRhoGDepth) { checkHydrostaticTank(2); }

namespace {
// A free cube of water, 10 particles a side, squeezed to 97 % of its spacing,
// with no gravity, walls or viscosity: only pressure acts. Returns the
// accelerations after one force pass, with particle `light` at fraction f
// of a full particle's mass (a water particle that sand has partly absorbed).
struct PressurePass {
  std::vector<Vec3> acceleration;
  std::vector<Real> mass;
};
PressurePass pressurePass(std::size_t light, double fraction) {
  OrderedJson scene = OrderedJson::parse(R"({
    "simulation": { "particleSpacing": 0.01, "endTime": 0.1, "gravity": [0, 0, 0], "artificialViscosity": 0 },
    "domain": { "min": [-0.1, -0.1, -0.1], "max": [0.2, 0.2, 0.2] },
    "materials": { "water": { "density": 1000, "viscosity": 0 } },
    "bodies": [ { "material": "water", "box": { "min": [0, 0, 0], "max": [0.1, 0.1, 0.1] } } ] })");
  World w = buildWorld(parseScene(scene, "squeezed-cube"));
  ParticleStore& ps = w.particles;
  const SimulationParams& p = w.params;
  for (std::size_t i = 0; i < ps.size(); ++i) ps.position[i] *= Real(0.97);
  ps.mass[light] *= Real(fraction);
  w.grid.build(ps.position, p.domainMin, p.domainMax - p.domainMin, p.supportRadius);
  findNeighbours(w.grid, ps.position, w.kernel, w.fluidNeighbours);
  findNeighbours(w.boundary.grid, ps.position, w.kernel, w.boundaryNeighbours);
  computeDensity(ps, w.fluidNeighbours, w.boundary, w.boundaryNeighbours, w.materials);
  computePressure(ps, w.materials);
  computeNonPressureAccelerations(ps, w.fluidNeighbours, w.boundary, w.boundaryNeighbours, w.materials,
                                  {p.gravity, p.smoothingLength, p.speedOfSound, p.artificialViscosity});
  addWcsphPressureAccelerations(ps, w.fluidNeighbours, w.boundary, w.boundaryNeighbours, w.materials);
  return {ps.acceleration, ps.mass};
}
}  // namespace

// A partly absorbed (light) water particle on the face of a squeezed cube:
// the pair pressure forces still cancel in sum (momentum holds), and the
// light particle is pushed out no faster than the full particle in its place
// (unscaled, the neighbours' pressure would give it 1/f times that).
TEST(Forces, LightWaterParticleIsNotShotOut) {
  const PressurePass full = pressurePass(0, 1.0);
  // The particle pushed out hardest (a corner of the cube) is made light.
  std::size_t corner = 0;
  const std::size_t n = full.acceleration.size();
  ASSERT_EQ(n, 1000u);
  Real strongest = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (full.acceleration[i].norm() > strongest) {
      strongest = full.acceleration[i].norm();
      corner = i;
    }
  const PressurePass light = pressurePass(corner, 0.2);
  Vec3d momentum = Vec3d::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    momentum += double(light.mass[i]) * light.acceleration[i].cast<double>();
    scale += double(light.mass[i]) * light.acceleration[i].cast<double>().norm();
  }
  EXPECT_LT(momentum.norm(), 1e-5 * scale) << "pair forces cancel";
  EXPECT_LE(light.acceleration[corner].norm(), 1.01 * full.acceleration[corner].norm());
  EXPECT_GT(light.acceleration[corner].norm(), 0.2 * full.acceleration[corner].norm()) << "but it is still pushed";
}

namespace {
// The interior pressure gradient over rho_0 g: a least-squares line of p
// against height, over the particles 2h from the walls, the floor and the
// surface (the 99.5th-percentile height) of scenes/hydrostatic.json's tank.
double interiorGradientOverRhoG(const World& w) {
  const ParticleStore& ps = w.particles;
  const double h2 = 2 * w.params.smoothingLength;
  std::vector<double> heights;
  for (const auto& x : ps.position) heights.push_back(x[1]);
  std::sort(heights.begin(), heights.end());
  const double top = heights[std::size_t(0.995 * double(heights.size() - 1))];
  double n = 0, sy = 0, sp = 0, syy = 0, syp = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec3 x = ps.position[i];
    if (x[0] < h2 || x[0] > 0.2 - h2 || x[2] < h2 || x[2] > 0.1 - h2 || x[1] < h2 || x[1] > top - h2) continue;
    const double y = x[1], p = ps.pressure[i];
    n += 1, sy += y, sp += p, syy += y * y, syp += y * p;
  }
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
  return -slope / (1000 * 9.81);
}
}  // namespace

// A quiet start (simulation.settleTime): the WCSPH tank, settled for 0.5 s,
// holds its interior pressure gradient within 3 % of rho_0 g in every frame
// at 20 fps from the first, where the lattice start rings acoustically (period
// 4H/c ~ 0.05 s) and frames swing by more than that for a second.
TEST(Validation, SettledTankHoldsRhoGInEveryFrame) {
  World settled = test::loadWorld("scenes/hydrostatic.json", {"simulation.settleTime=0.5"});
  World lattice = test::loadWorld("scenes/hydrostatic.json");
  EXPECT_GT(settled.settleSteps, 0u);
  EXPECT_EQ(settled.time, 0.0);
  EXPECT_EQ(settled.steps, 0u);
  double worstSettled = 0, worstLattice = 0;
  for (int frame = 1; frame <= 10; ++frame) {
    advanceTo(settled, 0.05 * frame);
    advanceTo(lattice, 0.05 * frame);
    worstSettled = std::max(worstSettled, std::abs(interiorGradientOverRhoG(settled) - 1));
    worstLattice = std::max(worstLattice, std::abs(interiorGradientOverRhoG(lattice) - 1));
  }
  RecordProperty("worstSettled", test::figure(worstSettled));
  RecordProperty("worstLattice", test::figure(worstLattice));
  EXPECT_LT(worstSettled, 0.03);
  EXPECT_GT(worstLattice, 0.03);  // the start that settling replaces
}

// Sand with "granularModel": "druckerPrager" (granular/plastic_stress.h).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "silt/granular/plastic_stress.h"
#include "silt/io/checkpoint.h"
#include "silt/io/frame_reader.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {
Mat3 diagonal(double a, double b, double c) { return Vec3(Real(a), Real(b), Real(c)).asDiagonal(); }
}  // namespace

// At Mohr-Coulomb failure in plane strain without volume change, the in-plane
// principal stresses sigma_1, sigma_3 satisfy (sigma_1 - sigma_3)/2 =
// c cos(phi) + p sin(phi) with p = -(sigma_1 + sigma_3)/2 (tension positive),
// and the out-of-plane stress is their mean. Such a state lies exactly on the
// Drucker-Prager surface (1); a state with half the deviator lies inside.
TEST(PlasticStress, YieldSurfaceIsMohrCoulombInPlaneStrain) {
  for (double phiDegrees : {0.0, 25.0, 38.0}) {
    for (double c : {0.0, 150.0}) {
      const double phi = phiDegrees * kPi / 180, p = 800;
      const double radius = c * std::cos(phi) + p * std::sin(phi);
      const Mat3 stress = diagonal(-p + radius, -p, -p - radius);  // sigma_1, sigma_2 = mean, sigma_3
      const Real yield = druckerPragerYield(Real(std::tan(phi)), Real(c), Real(p));
      EXPECT_NEAR(rootJ2(stress), yield, 1e-4 * (radius + 1)) << phiDegrees << " deg, c = " << c;
    }
  }
  // No strength in tension beyond the cohesion: p < 0 counts as 0.
  EXPECT_FLOAT_EQ(druckerPragerYield(Real(0.7), Real(100), Real(-500)), druckerPragerYield(Real(0.7), Real(100), Real(0)));
}

// The return scales the deviator onto the surface and leaves one inside alone.
TEST(PlasticStress, ProjectionScalesTheDeviatorOntoTheSurface) {
  Mat3 s = diagonal(300, -100, -200);
  const Real before = rootJ2(s);
  Mat3 inside = s;
  EXPECT_FALSE(projectOntoYieldSurface(inside, before * Real(1.01)));
  EXPECT_EQ(inside, s);
  EXPECT_TRUE(projectOntoYieldSurface(s, Real(50)));
  EXPECT_NEAR(rootJ2(s), 50, 1e-3);
  EXPECT_NEAR(s(0, 0) / s(1, 1), -3, 1e-5) << "the direction is kept";
}

// The stress force is antisymmetric per pair: one solve on a collapsing
// column leaves the sand's momentum unchanged to rounding, and the stress it
// keeps is deviatoric and within the surface.
TEST(PlasticStress, SolveConservesMomentumAndStaysOnOrInsideTheSurface) {
  World w = test::loadWorld("scenes/sand_column.json", {"materials.sand.granularModel=\"druckerPrager\""});
  advanceTo(w, 0.02);
  ParticleStore& ps = w.particles;
  // The lists at the current positions (the last step's are at its start).
  const SimulationParams& p = w.params;
  w.grid.build(ps.position, p.domainMin, p.domainMax - p.domainMin, p.supportRadius);
  findNeighbours(w.grid, ps.position, w.kernel, w.fluidNeighbours);
  Vec3d before = Vec3d::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    before += double(ps.mass[i]) * ps.velocity[i].cast<double>();
    scale += double(ps.mass[i]) * ps.velocity[i].cast<double>().norm();
  }
  PlasticStressReport report;
  solvePlasticStress(ps, w.fluidNeighbours, w.materials, w.plasticSettings, Real(1e-4), w.plastic, report);
  Vec3d after = Vec3d::Zero();
  for (std::size_t i = 0; i < ps.size(); ++i) after += double(ps.mass[i]) * ps.velocity[i].cast<double>();
  EXPECT_LT((after - before).norm(), 1e-5 * scale);
  EXPECT_GT(report.iterations, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(ps.granularStress[i].trace(), 0, 1e-3);
    EXPECT_LE(rootJ2(ps.granularStress[i]), w.plastic.yieldStress[i] * Real(1 + 1e-5) + Real(1e-6));
  }
}

// With druckerPrager the wall friction acts on every sand particle at once,
// before the stress solve (not deferred to rigid clusters, which this model
// has not): a cohesive block sliding at 0.6 m/s on a floor with Coulomb
// friction mu_w = 0.6 stops after v^2 / (2 mu_w g) = 3.06 cm, as a rigid body
// does, and keeps its shape. The block is strong (cohesionWet 5000 Pa: c = 5 kPa
// at its S = 0.4, the ideal saturation) against the shear that stops it, at
// most rho h mu_w g = 0.38 kPa at its base. (With the shipped 500 Pa its
// strength at the base is close to that shear, and it shears by 17 %.) The
// band on the distance, 20 %, is for the normal load: the wall friction takes
// it from the pressure of the grains beside the floor, and the pressure that
// WCSPH carries at rest is 0.6-1 of the overburden (docs/model.md). Without
// the wall friction the block would cross the 30 cm box.
TEST(Validation, DruckerPragerBlockStopsAtTheCoulombDistance) {
  World w = test::loadWorld("tests/data/sliding_block.json",
                            {"materials.sand.granularModel=\"druckerPrager\"", "materials.sand.cohesionWet=5000"});
  const std::size_t n = w.particles.size();
  auto centre = [&]() {
    Vec3d c = Vec3d::Zero();
    for (std::size_t i = 0; i < n; ++i) c += w.particles.position[i].cast<double>() / double(n);
    return c;
  };
  auto byId = [&]() {
    std::vector<Vec3d> x(n);
    for (std::size_t i = 0; i < n; ++i) x[w.particles.id[i]] = w.particles.position[i].cast<double>();
    return x;
  };
  const Vec3d centre0 = centre();
  const std::vector<Vec3d> start = byId();
  advanceTo(w, 0.25);  // it stops at v / (mu_w g) = 0.10 s
  ASSERT_EQ(w.particles.size(), n);
  const double slide = centre()[0] - centre0[0];
  const double coulomb = 0.6 * 0.6 / (2 * 0.6 * 9.81);
  RecordProperty("slideOverCoulomb", test::figure(slide / coulomb));
  EXPECT_NEAR(slide / coulomb, 1.0, 0.2);
  double speed = 0;
  for (std::size_t i = 0; i < n; ++i) speed = std::max(speed, double(w.particles.velocity[i].norm()));
  EXPECT_LT(speed, 0.01);
  const std::vector<Vec3d> end = byId();
  double worst = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      worst = std::max(worst, std::abs((end[a] - end[b]).norm() - (start[a] - start[b]).norm()));
  RecordProperty("worstDistanceChange", test::figure(worst / 0.04));
  EXPECT_LT(worst, 0.01 * 0.04);
}

// The stress solve stops on ordered sums and gathers per particle: a
// collapsing column, 5 cm high (with DFSPH's long steps, so that the solve iterates), is
// the same, state and stress-solve iterations, with one and two threads, and
// its stress survives a checkpoint.
TEST(PlasticStress, IdenticalWithOneAndTwoThreadsAndRestartsExactly) {
  const std::vector<std::string> overrides = {"materials.sand.granularModel=\"druckerPrager\"",
                                              "bodies.0.box.max=[0.05,0.05,0.03]",
                                              "simulation.pressureSolver=\"dfsph\"",
                                              "simulation.viscositySolver=\"implicit\"", "simulation.reorderEvery=3"};
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    World w = test::loadWorld("scenes/sand_column.json", overrides);
    advanceTo(w, 0.05);
    omp_set_num_threads(omp_get_num_procs());
    return std::make_pair(encodeCheckpoint(w, 3), w.granularIterations);
  };
  const auto one = run(1), two = run(2);
  EXPECT_GT(one.second, 0u);
  EXPECT_EQ(one.second, two.second);
  EXPECT_TRUE(one.first == two.first);

  World a = test::loadWorld("scenes/sand_column.json", overrides);
  advanceTo(a, 0.025);
  const std::filesystem::path dir = test::freshDir("plastic_restart");
  std::filesystem::create_directories(dir);
  writeCheckpoint(a, 1, (dir / "checkpoint.silt").string());
  World b = test::loadWorld("scenes/sand_column.json", overrides);
  readCheckpoint((dir / "checkpoint.silt").string(), b);
  advanceTo(a, 0.05);
  advanceTo(b, 0.05);
  EXPECT_TRUE(encodeCheckpoint(a, 2) == encodeCheckpoint(b, 2));
}

namespace {
// A moist column L0 = 5 cm long against the channel's end wall, in a slice
// four particles thick whose side faces slip (plane strain), at S = 0.2: with c_dry = 0 and
// S' = 0.4, LD09 eq. 6 gives it c = c_wet / 2. Returns the top of its back
// half over its first height, at endTime or as soon as it is under stopBelow
// (checked after each chunk of simulated time, whose end cuts a step as a
// frame time does). extra: overrides added after the column's own;
// stepsPerSecond, where given, receives the run's steps per simulated second.
double columnTop(double frictionAngle, double cohesion, double height, double dx, double endTime,
                 double stopBelow, const std::vector<std::string>& extra = {}, double* stepsPerSecond = nullptr,
                 double chunk = 0.05) {
  const std::string sand = R"({"type":"sand","density":1600,"frictionAngle":)" + std::to_string(frictionAngle) +
                           R"(,"cohesionWet":)" + std::to_string(2 * cohesion) +
                           R"(,"granularModel":"druckerPrager"})";
  const std::string slice = std::to_string(4 * dx);
  std::vector<std::string> overrides = {
      "simulation.particleSpacing=" + std::to_string(dx), "materials.sand=" + sand,
      "bodies.0.box.max=[0.05," + std::to_string(height) + "," + slice + "]", "bodies.0.saturation=0.2",
      "boundaries.0.box.max=[0.4," + std::to_string(height + 0.02) + "," + slice + "]",
      "domain.max=[0.42," + std::to_string(height + 0.04) + ",0.04]"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  World w = test::loadWorld("scenes/sand_column.json", overrides);
  auto top = [&] { return test::columnTop(w); };
  const double first = top();
  // Chunk k ends at k chunk, the last at endTime itself (a sum of chunks
  // would drift, and 1/24 s chunks would run past endTime to 10/24 s).
  for (int k = 1;; ++k) {
    const double t = std::min(endTime, chunk * k);
    advanceTo(w, t);
    if (t >= endTime || top() < stopBelow * first) break;
  }
  EXPECT_EQ(w.ledger.removedCount[0], 0u);
  if (stepsPerSecond) *stepsPerSecond = double(w.steps) / w.time;
  return top() / first;
}

// Terzaghi's critical height of a vertical cut, H_c = 4 c tan(45 + phi/2) / (rho g).
double criticalHeight(double frictionAngle, double cohesion) {
  return 4 * cohesion * std::tan((45 + frictionAngle / 2) * kPi / 180) / (1600 * 9.81);
}
double cohesionFor(double frictionAngle, double height) { return height / criticalHeight(frictionAngle, 1); }
}  // namespace

// Issue gate: for two friction angles and two cohesions, a column at 0.5 H_c
// keeps its top within 2 % over 1 s, and one at 2 H_c loses more than 20 % of
// its height within 1 s. The lower bound of limit analysis for a vertical cut
// is 0.5 H_c (Rankine) and the upper 0.96 H_c (3.83 c tan(45 + phi/2) / gamma),
// so the first must stand and the second must fall for any sound model.
TEST(Validation, CohesiveColumnStandsBelowItsCriticalHeightAndFailsAbove) {
  const double dx = 0.005;
  for (double phi : {25.0, 38.0}) {
    for (double Hc : {0.08, 0.12}) {
      const double c = cohesionFor(phi, Hc);
      ASSERT_NEAR(criticalHeight(phi, c), Hc, 1e-9);
      const double low = columnTop(phi, c, 0.5 * Hc, dx, 1.0, 0.0);
      const double high = columnTop(phi, c, 2 * Hc, dx, 1.0, 0.8);
      const std::string label = "phi " + std::to_string(int(phi)) + " H_c " + std::to_string(Hc) + " (c = " +
                                std::to_string(c) + " Pa)";
      RecordProperty("top_half_" + std::to_string(int(phi)) + "_" + std::to_string(int(100 * Hc)), test::figure(low));
      RecordProperty("top_two_" + std::to_string(int(phi)) + "_" + std::to_string(int(100 * Hc)), test::figure(high));
      EXPECT_GT(low, 0.98) << label << ": 0.5 H_c must stand";
      EXPECT_LT(high, 0.8) << label << ": 2 H_c must lose more than 20 % within 1 s";
    }
  }
}

// The same at dx / 2 (one friction angle and cohesion): the strength is the
// stress's, not the resolution's.
TEST(Validation, CriticalHeightHoldsAtHalfTheSpacing) {
  const double phi = 25, Hc = 0.08, c = cohesionFor(phi, Hc);
  EXPECT_GT(columnTop(phi, c, 0.5 * Hc, 0.0025, 1.0, 0.0), 0.98);
  EXPECT_LT(columnTop(phi, c, 2 * Hc, 0.0025, 1.0, 0.8), 0.8);
}

// Issue gate (step independence): halving the step, or cutting the steps at
// other times (the run advanced in 1/24 s chunks, as frames at 24 fps cut
// them, instead of 0.05 s), moves the height of the column at 2 H_c, once it
// has failed, by less than 3 % (phi = 25 degrees, H_c = 8 cm, read at 0.4 s,
// not stopped once it has lost 20 %: its top is then at rest, 0.4666 H0 from
// 0.35 to 0.5 s and 0.4663 at 1 s). The column at 0.5 H_c, which stands,
// keeps its top to 1e-4 with either step (0.99843 and 0.99841 after 1 s), so
// it is left to the gate above.
TEST(Validation, CriticalHeightIsIndependentOfTheStep) {
  const double phi = 25, Hc = 0.08, c = cohesionFor(phi, Hc), dx = 0.005;
  double stepsPerSecond = 0, halfStepsPerSecond = 0;
  const double top = columnTop(phi, c, 2 * Hc, dx, 0.4, 0.0, {}, &stepsPerSecond);
  const double halfStep = columnTop(phi, c, 2 * Hc, dx, 0.4, 0.0,
                                    {"simulation.maxTimeStep=" + test::figure(0.5 / stepsPerSecond)},
                                    &halfStepsPerSecond);
  const double frames = columnTop(phi, c, 2 * Hc, dx, 0.4, 0.0, {}, nullptr, 1.0 / 24);
  RecordProperty("top", test::figure(top));
  RecordProperty("topHalfStep", test::figure(halfStep));
  RecordProperty("topFrames24", test::figure(frames));
  EXPECT_GT(halfStepsPerSecond, 1.9 * stepsPerSecond);
  EXPECT_LT(top, 0.8);  // it failed
  EXPECT_NEAR(halfStep / top, 1, 0.03) << halfStep << " against " << top;
  EXPECT_NEAR(frames / top, 1, 0.03) << frames << " against " << top;
}

// With DFSPH, sand at rest keeps its density: the column at 0.5 H_c (phi = 25
// degrees, H_c = 8 cm) of the gate above, over 0.3 s, its interior (1-4 cm
// from the back wall, from 0.8 cm over the floor to 1.2 cm under the top)
// within 0.2 % of its rest density in the median, four times the density
// solve's tolerance. Solved one after the other, the pressure solve and the
// stress solve each undo the other's volumetric part, and the same column
// loses more than that (0.6 % by 0.2 s, 1 % by 0.6 s): the sequential coupling
// must fail the same bound, so that the measure can tell.
double standingColumnDensity(const std::string& coupling) {
  const double phi = 25, Hc = 0.08, c = cohesionFor(phi, Hc), dx = 0.005, height = 0.5 * Hc;
  const std::string sand = R"({"type":"sand","density":1600,"frictionAngle":)" + std::to_string(phi) +
                           R"(,"cohesionWet":)" + std::to_string(2 * c) + R"(,"granularModel":"druckerPrager"})";
  const std::string slice = std::to_string(4 * dx);
  World w = test::loadWorld(
      "scenes/sand_column.json",
      {"simulation.particleSpacing=" + std::to_string(dx), "materials.sand=" + sand,
       "bodies.0.box.max=[0.05," + std::to_string(height) + "," + slice + "]", "bodies.0.saturation=0.2",
       "boundaries.0.box.max=[0.4," + std::to_string(height + 0.02) + "," + slice + "]",
       "domain.max=[0.42," + std::to_string(height + 0.04) + ",0.04]", "simulation.pressureSolver=\"dfsph\"",
       "simulation.viscositySolver=\"implicit\"", "simulation.granularCoupling=\"" + coupling + "\""});
  advanceTo(w, 0.3);
  std::vector<double> ratios;
  const ParticleStore& ps = w.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec3& x = ps.position[i];
    if (x.x() > 0.01 && x.x() < 0.04 && x.y() > 0.008 && x.y() < height - 0.012)
      ratios.push_back(ps.density[i] / particleRestDensity(w.materials[ps.material[i]], ps.mass[i]));
  }
  EXPECT_GT(ratios.size(), 50u);
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

TEST(Validation, StandingSandKeepsItsDensityWithDfsph) {
  const double joint = standingColumnDensity("joint");
  const double sequential = standingColumnDensity("sequential");
  RecordProperty("joint", test::figure(joint));
  RecordProperty("sequential", test::figure(sequential));
  EXPECT_NEAR(joint, 1, 0.002);
  EXPECT_LT(sequential, 0.998);  // the measure sees the dilation
}

// Where a water column soaks a dry bed (the first run: 12 cm of water on a
// 1 cm bed, a moist castle beside it), the bed's grains are pushed, not thrown:
// over the first 0.05 s the sand moves at under a tenth of the water's speed
// and none leaves the domain. (With "granularAcceleration": "nesterov" the
// stress solve diverged here, at its 50-iteration cap, and threw sand out at
// 2-3.5 m/s by 0.05 s; LD09's sand moves at 0.02 m/s.)
TEST(Validation, DruckerPragerBedUnderAWaterColumnIsPushedNotThrown) {
  World w = test::loadWorld("scenes/first_run.json", {"materials.sand.granularModel=\"druckerPrager\""});
  double sandFastest = 0, waterFastest = 0;
  for (double t = 0.01; t < 0.05 + 1e-9; t += 0.01) {
    advanceTo(w, t);
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      const double speed = w.particles.velocity[i].cast<double>().norm();
      double& fastest = w.materials[w.particles.material[i]].isSand ? sandFastest : waterFastest;
      fastest = std::max(fastest, speed);
    }
  }
  RecordProperty("sandFastest", test::figure(sandFastest));
  RecordProperty("waterFastest", test::figure(waterFastest));
  for (std::size_t k = 0; k < w.materials.size(); ++k) {
    if (w.materials[k].isSand) {
      EXPECT_EQ(w.ledger.removedCount[k], 0u);
    }
  }
  EXPECT_GT(waterFastest, 0.5);  // the column is falling
  EXPECT_LT(sandFastest, 0.1 * waterFastest);
}

// From the scene file through `silt run` to the frames a user opens: with
// druckerPrager the PLY carries the stress the sand carries, six columns
// granularStress_xx ... _zx. It is a deviator (trace 0 to float rounding), it
// lies within the yield surface of the largest effective pressure in the
// frame (dry sand, c = 0: sqrt(J2) <= sin(phi) p_max), and the static sand at
// the column's foot carries some. An ld09 frame has no such columns.
TEST(PlasticStress, RunWritesTheStressToTheFrames) {
  const auto dir = test::freshDir("plastic_stress_frames");
  const test::CommandResult r = test::runSilt(
      "run " + test::sourcePath("scenes/sand_column.json") +
      " --set 'materials.sand.granularModel=\"druckerPrager\"' --end 0.04 --threads 2 --no-preview -o " + dir.string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  // The first frame after the start (1/30 s): the column is collapsing, and
  // most of its sand (1,174 of 1,200 grains) flows on the yield surface.
  // (0.04 s, not longer: under the sanitizers this run took 334 s for 0.1 s.)
  const Frame f = readPlyFrame((dir / "particles_000001.ply").string());
  const FrameAttribute* stress = nullptr;
  for (const auto& a : f.attributes)
    if (a.name == "granularStress") stress = &a;
  ASSERT_NE(stress, nullptr);
  ASSERT_EQ(stress->components, 6);
  const std::vector<float> pressure = frameColumn(f, "pressure"), porePressure = frameColumn(f, "porePressure");
  ASSERT_EQ(pressure.size(), f.count);
  double largestPressure = 0;
  for (std::size_t k = 0; k < f.count; ++k)
    largestPressure = std::max(largestPressure, double(pressure[k]) - double(porePressure[k]));
  const double sinPhi = std::sin(33.0 * kPi / 180);  // the scene's frictionAngle
  double largestShear = 0;
  for (std::size_t k = 0; k < f.count; ++k) {
    const float* v = &stress->floats[6 * k];
    Mat3 m;
    m << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
    const double size = std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]);
    EXPECT_LE(std::abs(double(m.trace())), 1e-5 * size + 1e-6) << "particle " << k;
    largestShear = std::max(largestShear, double(rootJ2(m)));
  }
  RecordProperty("largestRootJ2", test::figure(largestShear));
  RecordProperty("yieldAtLargestPressure", test::figure(sinPhi * largestPressure));
  EXPECT_GT(largestShear, 0);
  EXPECT_LE(largestShear, sinPhi * largestPressure * (1 + 1e-4));

  const auto ld09 = test::freshDir("plastic_stress_frames_ld09");
  const test::CommandResult q = test::runSilt("run " + test::sourcePath("scenes/sand_column.json") +
                                              " --end 0.04 --threads 2 --no-preview -o " + ld09.string());
  ASSERT_EQ(q.exitCode, 0) << q.output;
  const Frame g = readPlyFrame((ld09 / "particles_000001.ply").string());
  for (const auto& a : g.attributes) EXPECT_NE(a.name, "granularStress");
}

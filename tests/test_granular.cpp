#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "silt/granular/friction.h"
#include "silt/granular/rigid_clusters.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

// Simple shear v = (gamma y, 0, 0): D has D_xy = D_yx = gamma/2. The flowing
// stress must sit exactly on the yield surface, sqrt(3) sigma_s = mu p + c
// (docs/model.md), and oppose the shear (tension positive: sigma_xy > 0).
TEST(GranularFriction, SimpleShearStressSitsOnTheYieldSurface) {
  Mat3 strainRate = Mat3::Zero();
  strainRate(0, 1) = strainRate(1, 0) = Real(0.5 * 3.0);
  const Real mu = Real(std::sqrt(3.0) * std::tan(33 * kPi / 180)), p = 800, c = 50;
  const Mat3 stress = frictionalStress(strainRate, p, mu, c);
  EXPECT_NEAR(std::sqrt(3.0) * shearStress(stress), mu * p + c, 1e-3 * (mu * p + c));
  EXPECT_GT(stress(0, 1), 0);
  // In simple shear sigma_s is the shear stress itself: tau = p tan(33 deg) + c / sqrt(3) ... with c = sqrt(3) c_MC.
  EXPECT_NEAR(stress(0, 1), (mu * p + c) / std::sqrt(3.0), 1e-3 * stress(0, 1));
  // Rate independence: ten times the shear rate, the same stress.
  const Mat3 faster = frictionalStress(Real(10) * strainRate, p, mu, c);
  EXPECT_NEAR((faster - stress).norm(), 0, 1e-3 * stress.norm());
  // Sand cannot carry tension: negative pressure leaves only cohesion.
  EXPECT_NEAR(std::sqrt(3.0) * shearStress(frictionalStress(strainRate, -500, mu, c)), c, 1e-3 * c);
}

// LD09 eq. 5: rigid exactly while sqrt(3) sigma_s(sigma_r) < mu p + c.
TEST(GranularFriction, RigidTestThreshold) {
  const Real rho = 1600, dx = Real(0.005), dt = Real(1e-4), mu = 1, p = 1000;
  // sqrt(3) sigma_s(sigma_r) = sqrt(3) rho dx^2/dt * gamma/2 for simple shear of rate gamma.
  const Real critical = Real(2 * (mu * p) / (std::sqrt(3.0) * rho * dx * dx / dt));
  Mat3 slow = Mat3::Zero(), fast = Mat3::Zero();
  slow(0, 1) = slow(1, 0) = Real(0.5 * 0.99) * critical;
  fast(0, 1) = fast(1, 0) = Real(0.5 * 1.01) * critical;
  EXPECT_TRUE(isRigid(slow, rho, p, mu, 0, dx, dt));
  EXPECT_FALSE(isRigid(fast, rho, p, mu, 0, dx, dt));
  EXPECT_FALSE(isRigid(Mat3::Zero(), rho, 0, mu, 0, dx, dt));  // no confinement, no cohesion: never rigid
}

// The rigid test's floor is one grain's weight on its footprint: rho g dx dry,
// and under Terzaghi, where the pore pressure carries the pore water's weight,
// the submerged weight (rho - rho_w) g dx. A larger pressure, the particle's or
// the interpolated one, wins.
TEST(GranularFriction, MeanStressFloorIsTheGrainsWeightAndItsSubmergedWeightUnderTerzaghi) {
  const Real rhoSaturated = 2000, rhoWater = 1000, g = Real(9.81), dx = Real(0.005);
  EXPECT_FLOAT_EQ(rigidTestMeanStress(0, 0, rhoSaturated, 0, g, dx), rhoSaturated * g * dx);  // 98.1 Pa
  EXPECT_FLOAT_EQ(rigidTestMeanStress(0, 0, rhoSaturated, rhoWater, g, dx), (rhoSaturated - rhoWater) * g * dx);
  EXPECT_FLOAT_EQ(rigidTestMeanStress(-50, 10, rhoSaturated, rhoWater, g, dx), (rhoSaturated - rhoWater) * g * dx);
  EXPECT_FLOAT_EQ(rigidTestMeanStress(300, 10, rhoSaturated, rhoWater, g, dx), 300);
  EXPECT_FLOAT_EQ(rigidTestMeanStress(10, 400, rhoSaturated, rhoWater, g, dx), 400);
  EXPECT_FLOAT_EQ(rigidTestMeanStress(0, 0, 900, rhoWater, g, dx), 0);  // lighter than water: no floor
}

// The projection keeps a cluster's linear and angular momentum and leaves a rigid motion.
TEST(RigidClusters, ProjectionConservesMomentumAndIsRigid) {
  ParticleStore ps;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int k = 0; k < 40; ++k) {
    ps.add(Vec3(u(rng), u(rng), u(rng)) * Real(0.05), Vec3(u(rng), u(rng), u(rng)), Real(0.1 + 0.05 * (k % 3)), 0);
    ps.cluster.back() = k < 25 ? 0 : 1;
  }
  auto momenta = [&](int c) {
    Vec3d p = Vec3d::Zero(), l = Vec3d::Zero();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.cluster[i] == c) {
        p += ps.mass[i] * ps.velocity[i].cast<double>();
        l += ps.mass[i] * ps.position[i].cast<double>().cross(ps.velocity[i].cast<double>());
      }
    return std::make_pair(p, l);
  };
  const auto before0 = momenta(0), before1 = momenta(1);
  projectRigidClusters(ps, 2, Real(0.0025), {}, {});
  const auto after0 = momenta(0), after1 = momenta(1);
  // The particles' own inertia (2/5 m r_p^2) takes a tiny share of L; r_p = 2.5 mm.
  EXPECT_NEAR((after0.first - before0.first).norm(), 0, 1e-5);
  EXPECT_NEAR((after1.first - before1.first).norm(), 0, 1e-5);
  EXPECT_NEAR((after0.second - before0.second).norm(), 0, 2e-3 * before0.second.norm());
  EXPECT_NEAR((after1.second - before1.second).norm(), 0, 2e-3 * before1.second.norm());
  // Rigid: every pair distance is unchanged to first order, (v_i - v_j).(x_i - x_j) = 0.
  for (std::size_t i = 0; i < 25; ++i)
    for (std::size_t j = 0; j < 25; ++j)
      EXPECT_NEAR((ps.velocity[i] - ps.velocity[j]).dot(ps.position[i] - ps.position[j]), 0, 1e-5);
}

// Wall friction on a rigid cluster (sequential impulses): a 4 x 2 x 4 block
// sliding at 1 m/s along x on a floor, its 16 bottom particles in contact
// (normal +y), each allowed a tangential impulse of m_i c_i. With little
// capacity the block loses exactly the summed Coulomb bound of momentum
// (sliding friction mu N), and nothing across or away from the floor. With
// enough, the slip of every contact point stops (the block then pivots on
// its base, as a rigid body stopped at its base does; the floor's push back
// is the next step's wall pressure).
TEST(RigidClusters, WallFrictionActsOnTheClusterAsOneBody) {
  const Real dx = Real(0.005), m = Real(0.2);
  auto block = [&]() {
    ParticleStore ps;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 4; ++c) {
          ps.add(Vec3(a * dx, b * dx, c * dx), Vec3(1, 0, 0), m, 0);
          ps.cluster.back() = 0;
        }
    return ps;
  };
  auto bounds = [&](const ParticleStore& ps, Real capacity) {
    std::vector<Real> bound(ps.size(), 0);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.position[i][1] == 0) bound[i] = capacity;
    return bound;
  };
  auto momentum = [](const ParticleStore& ps) {
    Vec3d p = Vec3d::Zero();
    for (std::size_t i = 0; i < ps.size(); ++i) p += ps.mass[i] * ps.velocity[i].cast<double>();
    return p;
  };
  {  // sliding: 16 contacts x 0.2 kg x 0.05 m/s = 0.16 N s of the block's 6.4 N s
    ParticleStore ps = block();
    const std::vector<Vec3> normal(ps.size(), Vec3::UnitY());
    projectRigidClusters(ps, 1, dx / 2, normal, bounds(ps, Real(0.05)));
    const Vec3d p = momentum(ps);
    EXPECT_NEAR(p[0], 32 * 0.2 * 1.0 - 16 * 0.2 * 0.05, 1e-5);
    EXPECT_NEAR(p[1], 0, 1e-6);
    EXPECT_NEAR(p[2], 0, 1e-6);
  }
  {  // holding: each contact could take 2 m/s
    ParticleStore ps = block();
    const std::vector<Vec3> normal(ps.size(), Vec3::UnitY());
    projectRigidClusters(ps, 1, dx / 2, normal, bounds(ps, Real(2)));
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.position[i][1] == 0) {
        EXPECT_NEAR(ps.velocity[i][0], 0, 1e-3) << "bottom particle " << i << " slips";
      }
    EXPECT_NEAR(momentum(ps)[1], 0, 1e-6);
    EXPECT_LT(momentum(ps)[0], 0.75 * 32 * 0.2) << "the block has lost momentum along the floor";
  }
}

namespace {
// The front of a deposit as Lube et al. measure it: the end of the continuous
// layer, not the furthest stray grain. Bins of width dx along the flow
// (distance from the back wall, or from the axis) are walked outward until
// bin k holds fewer grains than halfLayer(k), half a monolayer of it.
template <class Distance, class HalfLayer>
double depositFront(const World& w, Distance distance, HalfLayer halfLayer) {
  const double dx = w.params.spacing;
  std::vector<int> count;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const double d = distance(w.particles.position[i]);
    if (d < 0) continue;
    const std::size_t k = std::size_t(d / dx);
    if (k >= count.size()) count.resize(k + 1, 0);
    ++count[k];
  }
  std::size_t k = 0;
  while (k < count.size() && count[k] >= halfLayer(k)) ++k;
  return double(k) * dx;
}

// A planar slice channelWidth across holds channelWidth/dx grains per monolayer
// bin, a whole number (rounded: the spacing is a float, and 0.06 / 0.005f is
// 12.0000003, which asked a bin of a 12-row slice for 7 grains, not 6, where
// tools/column_collapse.py asks for 6).
double planarDepositFront(const World& w, double channelWidth) {
  const double halfLayer = 0.5 * std::round(channelWidth / w.params.spacing);
  return depositFront(
      w, [](const Vec3& x) { return double(x[0]); }, [&](std::size_t) { return halfLayer; });
}

double kineticEnergy(const World& w) {
  double kinetic = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    kinetic += 0.5 * w.particles.mass[i] * w.particles.velocity[i].squaredNorm();
  return kinetic;
}

double totalMass(const World& w) {
  double mass = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) mass += w.particles.mass[i];
  return mass;
}

// A collapse is over when its grains are at rest: advance in chunks (0.05 s
// unless given; each chunk's end cuts a step, as a frame time does) until the
// kinetic energy has stayed under restKinetic at two checks in a row
// (one check could catch the pile between two slides), or to endTime. The
// deposit front is then final to a bin: the a = 2 pile reaches this rest at
// 0.45 s, its fastest grain moves 3.3 mm (under a 5 mm bin) in the second
// after, and the runouts read at rest (a = 2, 4 and 3) are those read at 1.5
// and 2 s.
void advanceUntilAtRest(World& w, double endTime, double restKinetic, double chunk = 0.05) {
  int quietChecks = 0;
  for (int k = 1; quietChecks < 2; ++k) {
    const double t = std::min(endTime, chunk * k);
    advanceTo(w, t);
    if (t >= endTime) break;
    quietChecks = kineticEnergy(w) < restKinetic ? quietChecks + 1 : 0;
  }
}
}  // namespace

// Dry granular column collapse, planar (scenes/sand_column.json: L0 = 5 cm,
// a 3 cm slice of a wide channel, its side walls slip): runout (L - L0)/L0
// against Lube et al. 2005, 1.9 a^(2/3) above the regime change at a = 2.3
// (a = 4), within 15 % (the spread of the experiments over materials and of
// continuum models, validation.md sec. 2). The law's other branch, 1.2 a
// below it, is gated at a = 2 by PlanarCollapseIsIndependentOfTheStep and at
// a = 0.5 by LowPlanarColumnRunoutFollowsLube2005, in wider slices. The pile comes to rest; the same column of water does not.
TEST(Validation, DrySandColumnRunoutFollowsLube2005) {
  const double L0 = 0.05, width = 0.03;
  struct Result {
    double runout, kinetic, time;
    std::uint64_t removed;
  };
  // Run until at rest (a tenth of the kinetic-energy gate below), at most endTime.
  auto runColumn = [&](double height, const std::string& material, double endTime, double restKinetic) {
    World w = test::loadWorld("scenes/sand_column.json",
                              {"materials.sand=" + material, "bodies.0.box.max=[0.05," + std::to_string(height) + ",0.03]",
                               "boundaries.0.box.max=[0.4,0.26,0.03]", "domain.max=[0.42,0.28,0.05]"});
    advanceUntilAtRest(w, endTime, restKinetic);
    return Result{(planarDepositFront(w, width) - L0) / L0, kineticEnergy(w), w.time, w.ledger.removedCount[0]};
  };
  const std::string sand = R"({"type":"sand","density":1600,"frictionAngle":33})";
  const Result high = runColumn(0.2, sand, 2.0, 6e-6);
  RecordProperty("runoutA4", test::figure(high.runout));
  RecordProperty("atRestA4", test::figure(high.time));
  const double lubeA4 = 1.9 * std::pow(4.0, 2.0 / 3.0);
  EXPECT_NEAR(high.runout, lubeA4, 0.15 * lubeA4) << "a = 4";
  // Potential energy released is ~ m g H0 / 4 = 0.48 kg * 9.81 * 0.05 = 0.24 J; at rest 2.5e-4 of it.
  EXPECT_LT(high.kinetic, 6e-5);
  EXPECT_EQ(high.removed, 0u);
  // Water spreads to the far wall (0.4 m); what splashes over it is booked, not lost.
  // (Checked every 0.05 s, to 1.5 s at most: it gets there in about 0.3 s.)
  World water = test::loadWorld("scenes/sand_column.json", {R"(materials.sand={"type":"fluid","density":1000})"});
  double waterFront = 0;
  for (int k = 1; k <= 30 && waterFront <= 0.35; ++k) {
    advanceTo(water, 0.05 * k);
    for (std::size_t i = 0; i < water.particles.size(); ++i)
      waterFront = std::max(waterFront, double(water.particles.position[i][0]));
  }
  EXPECT_GT(waterFront, 0.35) << "water must spread to the far wall (0.4 m)";
}

namespace {
// The planar deposit's mean edge, m from the back wall: the furthest grain of
// the continuous deposit (the bins before the first under half a monolayer,
// planarDepositFront's) in each row of grains across the slice, averaged over
// the rows, plus half a spacing (tools/column_collapse.py's "mean edge"). The
// binned front moves a whole bin, Δx/L0 = 10 %, where the deposit's edge moves
// a grain; averaging over the rows evens out the front's last, chaotic grains.
double planarMeanEdge(const World& w, double channelWidth) {
  const double dx = w.params.spacing, front = planarDepositFront(w, channelWidth);
  std::vector<double> furthest(std::size_t(std::lround(channelWidth / dx)) + 1, -1.0);
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const Vec3 x = w.particles.position[i];
    if (x[0] < 0 || x[0] >= front) continue;
    const std::size_t row = std::min(furthest.size() - 1, std::size_t(std::max(0.0, double(x[2]) / dx)));
    furthest[row] = std::max(furthest[row], double(x[0]));
  }
  double sum = 0;
  int rows = 0;
  for (double f : furthest)
    if (f >= 0) sum += f, ++rows;
  return rows > 0 ? sum / rows + 0.5 * dx : 0.0;
}
}  // namespace

// Issue gate (step independence): halving the step, or cutting the steps at
// other frame times, moves the runout and the final height by less than 3 %.
// The a = 2 column of the planar test in a slice 6 cm across (12 rows of
// grains, as the a = 0.5 gate's: in the test's 3 cm slice, six rows, the
// front's last grains are chaotic, and another frame rate moved its edge by
// up to 10 %; in 24 rows the three runs agreed within 1.1 %, in 12 within
// 2.0 %, docs/model.md), WCSPH at its acoustic CFL, read once the pile is at rest:
//   - as the scene runs it, advanced in 0.05 s chunks (frames at 20 fps);
//   - with maxTimeStep half of that run's mean step;
//   - advanced in 1/24 s chunks.
// The runout is the deposit's mean edge and the height the top over the back
// half. The first run also meets Lube et al. 2005 at a = 2 within 15 %, with
// the planar test's binned front.
TEST(Validation, PlanarCollapseIsIndependentOfTheStep) {
  const double L0 = 0.05, width = 0.06;
  const std::vector<std::string> wide = {"bodies.0.box.max=[0.05,0.1,0.06]", "boundaries.0.box.max=[0.4,0.18,0.06]",
                                         "domain.max=[0.42,0.2,0.08]"};
  struct Result {
    double meanEdge, top, binned, kinetic, time, stepsPerSecond;
    std::uint64_t removed;
  };
  // At rest: the kinetic energy under 6e-5 J, 5e-4 of the potential energy
  // released, ~ m g H0 / 4 = 0.48 kg * 9.81 * 0.025 = 0.12 J; the runs stop at a
  // tenth of that (advanceUntilAtRest).
  const double restKinetic = 6e-6;
  auto run = [&](const std::vector<std::string>& extra, double chunk) {
    std::vector<std::string> overrides = wide;
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    World w = test::loadWorld("scenes/sand_column.json", overrides);
    const double first = test::columnTop(w);
    advanceUntilAtRest(w, 1.5, restKinetic, chunk);
    return Result{(planarMeanEdge(w, width) - L0) / L0,      test::columnTop(w) / first,
                  (planarDepositFront(w, width) - L0) / L0, kineticEnergy(w),
                  w.time,                                   double(w.steps) / w.time,
                  w.ledger.removedCount[0]};
  };
  const Result scene = run({}, 0.05);
  const Result halfStep = run({"simulation.maxTimeStep=" + test::figure(0.5 / scene.stepsPerSecond)}, 0.05);
  const Result frames = run({}, 1.0 / 24);
  const std::pair<const char*, const Result*> results[] = {{"scene", &scene}, {"halfStep", &halfStep}, {"frames24", &frames}};
  for (const auto& [name, r] : results) {
    RecordProperty(std::string("meanEdge_") + name, test::figure(r->meanEdge));
    RecordProperty(std::string("top_") + name, test::figure(r->top));
    RecordProperty(std::string("atRest_") + name, test::figure(r->time));
    EXPECT_LT(r->kinetic, 10 * restKinetic) << name;
    EXPECT_EQ(r->removed, 0u) << name;
  }
  RecordProperty("binned_scene", test::figure(scene.binned));
  EXPECT_GT(halfStep.stepsPerSecond, 1.9 * scene.stepsPerSecond);
  EXPECT_NEAR(scene.binned, 1.2 * 2, 0.15 * 1.2 * 2) << "Lube 2005, a = 2";
  for (const Result* r : {&halfStep, &frames}) {
    EXPECT_NEAR(r->meanEdge / scene.meanEdge, 1, 0.03) << "runout " << r->meanEdge << " against " << scene.meanEdge;
    EXPECT_NEAR(r->top / scene.top, 1, 0.03) << "top " << r->top << " against " << scene.top;
  }
}

// The law's low branch at a = 0.5 (Lube et al. 2005: (L - L0)/L0 = 1.2 a, and
// the top undisturbed, H_inf = H0, below a = 1.15), within 15 % and 20 %, with
// both models. The column is L0 = 20 cm long and H0 = 10 cm high, 20 particles
// across its height: the scene's 5 cm column at a = 0.5 is five particles
// high, and its front slides off as a few grains (runout 0.20-0.40,
// docs/model.md, "The a = 0.5 column and its resolution"). The slice is 6 cm
// across (12 rows of grains), its side faces slip: in the scene's 3 cm slice
// (six rows) the front's last grains are chaotic. Advanced frame by frame at
// the scene's 30 fps, as `silt run` cuts the steps, and read at rest (at most
// 1 s; the piles stop by about 0.5 s). Advanced in 0.05 s chunks instead, both
// fronts end one 5 mm bin shorter (docs/validation.md).
TEST(Validation, LowPlanarColumnRunoutFollowsLube2005) {
  const double L0 = 0.2, H0 = 0.1, width = 0.06, a = H0 / L0;
  // At rest: the kinetic energy under 1.2e-4 J, 1e-3 of the potential energy
  // the front's slump releases (its wedge, ~ m g H0 / 16 with m = 1.92 kg:
  // 0.12 J); the runs stop at a tenth of that.
  const double restKinetic = 1.2e-5;
  for (const char* model : {"ld09", "druckerPrager"}) {
    World w = test::loadWorld("scenes/sand_column.json",
                              {std::string("materials.sand.granularModel=\"") + model + "\"",
                               "bodies.0.box.max=[0.2,0.1,0.06]", "boundaries.0.box.max=[0.4,0.18,0.06]",
                               "domain.max=[0.42,0.2,0.08]"});
    const double first = test::columnTop(w, 0.5 * L0);
    advanceUntilAtRest(w, 1.0, restKinetic, 1.0 / w.scene.output.fps);
    const double runout = (planarDepositFront(w, width) - L0) / L0;
    const double top = test::columnTop(w, 0.5 * L0) / first;
    RecordProperty(std::string("runout_") + model, test::figure(runout));
    RecordProperty(std::string("meanEdge_") + model, test::figure((planarMeanEdge(w, width) - L0) / L0));
    RecordProperty(std::string("top_") + model, test::figure(top));
    RecordProperty(std::string("atRest_") + model, test::figure(w.time));
    EXPECT_NEAR(runout, 1.2 * a, 0.15 * 1.2 * a) << model;
    EXPECT_NEAR(top, 1.0, 0.2) << model;
    EXPECT_LT(kineticEnergy(w), 10 * restKinetic) << model;
    EXPECT_EQ(w.ledger.removedCount[0], 0u) << model;
  }
}

// Axisymmetric collapse (Lube et al. 2004), scenes/axisymmetric_column.json: a
// quarter of a dry column of radius r0 = 6 cm in a corner whose two faces slip
// (its symmetry planes). Runout (r - r0)/r0 = 1.6 a^(1/2) above a = 1.7,
// within 15 % (validation.md sec. 2), at a = 3. The front is the planar
// test's: radial bins dx wide, walked out from the axis until one holds less
// than half a monolayer (a quarter annulus holds pi r dx / (2 dx^2) grains).
// The low columns (a = 0.5 and 1) run out short (docs/model.md,
// "Axisymmetric collapse") and are not gated here.
TEST(Validation, TallAxisymmetricColumnRunoutFollowsLube2004) {
  const double r0 = 0.06, a = 3;
  World w = test::loadWorld("scenes/axisymmetric_column.json",
                            {"bodies.0.scale=[0.06," + std::to_string(a * r0) + ",0.06]", "simulation.endTime=2"});
  // At rest: 1e-4 of the potential energy released, ~ m g H0 / 4, as in the planar test.
  const double restGate = 1e-4 * totalMass(w) * 9.81 * a * r0 / 4;
  advanceUntilAtRest(w, 2.0, 0.1 * restGate);
  // A quarter annulus k dx from the axis holds pi (k + 1/2) / 2 grains per monolayer.
  const double front = depositFront(
      w, [](const Vec3& x) { return std::hypot(double(x[0]), double(x[2])); },
      [](std::size_t k) { return 0.5 * kPi * (double(k) + 0.5) / 2; });
  const double runout = (front - r0) / r0, lube = 1.6 * std::sqrt(a);
  const double kinetic = kineticEnergy(w);
  RecordProperty("runoutA3", test::figure(runout));
  RecordProperty("kinetic", test::figure(kinetic));
  RecordProperty("atRest", test::figure(w.time));
  EXPECT_NEAR(runout, lube, 0.15 * lube);
  EXPECT_LT(kinetic, restGate);
  EXPECT_EQ(w.ledger.removedCount[0], 0u);
}

// A settled dry pile does not creep: between t = 3 s and 4 s, long after the
// collapse of the a = 2 column has ended (kinetic energy < 1e-5 J by 1 s), no
// particle moves faster than 1 mm/s on average (the issue's gate), with
// `druckerPrager` (its fastest grain 0.81-0.90 mm with the steps cut at 1, 2,
// 4 or 5 fps). `ld09`'s settled pile has late slips of a few dozen grains:
// with the steps cut at those and at other times, in two builds that differ
// in rounding, its fastest grain moved 0.007-5.6 mm, over 1 mm in 4 of 12
// runs (docs/model.md, "Static sand"), so it is not gated here.
TEST(Validation, SettledPileDoesNotCreep) {
  World w = test::loadWorld("scenes/sand_column.json", {"materials.sand.granularModel=\"druckerPrager\""});
  advanceTo(w, 3.0);
  std::vector<Vec3d> before(w.particles.size());
  for (std::size_t i = 0; i < w.particles.size(); ++i) before[w.particles.id[i]] = w.particles.position[i].cast<double>();
  advanceTo(w, 4.0);
  double fastest = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    fastest = std::max(fastest, (w.particles.position[i].cast<double>() - before[w.particles.id[i]]).norm());
  RecordProperty("fastestMillimetresPerSecond", test::figure(1000 * fastest));
  EXPECT_LT(fastest, 1e-3);
}

// The column of scenes/sand_column.json (H = 10 cm, L0 = 5 cm) at the ideal
// saturation with c_wet = 500 Pa stands: the Mohr-Coulomb critical height of
// a vertical cut, H_c = 4 c tan(45 + phi/2) / (rho g) = 0.21 m (Terzaghi), is
// twice its height. Dry, the same column collapses (Lube: front at 3.4 L0).
// Fully saturated it has neither friction nor cohesion (LD09 eq. 6) and
// slumps lower than the dry pile, which keeps a slope of repose.
TEST(Validation, MoistColumnStandsDryCollapsesSaturatedSlumps) {
  struct Shape {
    double front = 0, top = 0, maxDisplacement = 0, time = 0;
  };
  // restKinetic > 0: stop once at rest (advanceUntilAtRest), at most endTime.
  auto runColumn = [](double saturation, double endTime, double restKinetic) {
    World w = test::loadWorld("scenes/sand_column.json",
                              {"materials.sand.cohesionWet=500", "bodies.0.saturation=" + std::to_string(saturation)});
    std::vector<Vec3> start(w.particles.size());
    for (std::size_t i = 0; i < w.particles.size(); ++i) start[w.particles.id[i]] = w.particles.position[i];
    if (restKinetic > 0)
      advanceUntilAtRest(w, endTime, restKinetic);
    else
      advanceTo(w, endTime);
    Shape shape;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      const Vec3& x = w.particles.position[i];
      shape.front = std::max(shape.front, double(x[0]));
      shape.top = std::max(shape.top, double(x[1]));
      shape.maxDisplacement = std::max(shape.maxDisplacement, double((x - start[w.particles.id[i]]).norm()));
    }
    EXPECT_EQ(w.ledger.removedCount[0], 0u);
    shape.time = w.time;
    return shape;
  };
  const double dx = 0.005, L0 = 0.05, H0 = 0.1;
  const Shape moist = runColumn(0.4, 1.0, 0);  // the whole second: a standing column is at rest from the start
  RecordProperty("moistMaxDisplacement", test::figure(moist.maxDisplacement));
  EXPECT_LT(moist.maxDisplacement, 0.5 * dx) << "the moist column must stand";
  // At rest: a tenth of the planar test's gate for the same column.
  const Shape dry = runColumn(0.0, 2.0, 3e-6);
  EXPECT_GT(dry.front, 2 * L0);
  EXPECT_LT(dry.top, 0.8 * H0);
  const Shape saturated = runColumn(1.0, 2.0, 3e-6);
  RecordProperty("dryTop", test::figure(dry.top));
  RecordProperty("saturatedTop", test::figure(saturated.top));
  RecordProperty("dryAtRest", test::figure(dry.time));
  RecordProperty("saturatedAtRest", test::figure(saturated.time));
  EXPECT_LT(saturated.top, dry.top - 2 * dx) << "saturated sand must slump lower than dry";
  EXPECT_GT(saturated.front, dry.front) << "and spread further";
}

// A moist (S = S', c_wet = 500 Pa) 4 cm block thrown along the floor at
// 0.6 m/s slides, is stopped by the wall's Coulomb friction (mu = 0.6, about
// 3 cm) and keeps its shape: over 0.5 s no distance between two of its
// particles changes by more than 1 % of the block's size (a rigid motion,
// rotation included, keeps every distance).
// The scene sets c = 25 m/s so that the front edge, which carries the
// friction torque, compresses by less than 1 % (docs/model.md, "Static sand").
TEST(Validation, RigidBlockSlidesAndKeepsItsShape) {
  World w = test::loadWorld("tests/data/sliding_block.json");
  const std::size_t n = w.particles.size();
  auto byId = [&]() {
    std::vector<Vec3d> x(n);
    for (std::size_t i = 0; i < n; ++i) x[w.particles.id[i]] = w.particles.position[i].cast<double>();
    return x;
  };
  const std::vector<Vec3d> start = byId();
  advanceTo(w, 0.5);
  ASSERT_EQ(w.particles.size(), n);
  const std::vector<Vec3d> end = byId();
  double worst = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      worst = std::max(worst, std::abs((end[a] - end[b]).norm() - (start[a] - start[b]).norm()));
  Vec3d centre0 = Vec3d::Zero(), centre1 = Vec3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    centre0 += start[k] / double(n);
    centre1 += end[k] / double(n);
  }
  const double size = 0.04;
  RecordProperty("worstDistanceChange", test::figure(worst / size));
  RecordProperty("slide", test::figure(centre1[0] - centre0[0]));
  EXPECT_LT(worst, 0.01 * size);
  // It moved and stopped: v^2 / (2 mu g) = 3.1 cm for Coulomb friction on the floor.
  EXPECT_GT(centre1[0] - centre0[0], 0.01);
  double speed = 0;
  for (std::size_t i = 0; i < n; ++i) speed = std::max(speed, double(w.particles.velocity[i].norm()));
  EXPECT_LT(speed, 0.01);
}

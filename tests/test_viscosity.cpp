// The viscosity solvers (simulation.viscositySolver, fluid/viscosity_solver.h)
// against the decay of a shear wave, and the implicit one's conservation,
// determinism and step independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "silt/core/material.h"
#include "silt/fluid/non_pressure_forces.h"
#include "silt/io/checkpoint.h"
#include "silt/scene/scene_parser.h"
#include "silt/sim/step.h"
#include "test_support.h"

using namespace silt;

namespace {

constexpr double kNu = 0.01;        // m^2/s
constexpr double kThickness = 0.05; // L: the slab's thickness along y (10 layers of 5 mm)
constexpr double kWidth = 0.2;      // along x and z
constexpr double kSpeed = 1e-3;     // U, m/s: small, so that the slab barely moves

// A free slab of fluid without gravity, v_x = U cos(pi y / L). Its free faces
// y = 0 and y = L carry no shear stress (dv_x/dy = 0 there), so the profile
// is the slab's slowest shear mode and decays as exp(-nu (pi/L)^2 t).
World shearSlab(const std::string& solver, double maxTimeStep) {
  OrderedJson scene = OrderedJson::parse(R"({
    "simulation": { "particleSpacing": 0.005, "gravity": [0, 0, 0], "speedOfSound": 1, "artificialViscosity": 0 },
    "domain": { "min": [-0.1, -0.1, -0.1], "max": [0.3, 0.15, 0.3] },
    "materials": { "syrup": { "density": 1000, "viscosity": 0.01 } },
    "bodies": [ { "material": "syrup", "box": { "min": [0, 0, 0], "max": [0.2, 0.05, 0.2] } } ] })");
  scene["simulation"]["viscositySolver"] = solver;
  scene["simulation"]["maxTimeStep"] = maxTimeStep;
  World w = buildWorld(parseScene(scene, "shear-slab"));
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    w.particles.velocity[i] = Vec3(Real(kSpeed * std::cos(kPi * w.particles.position[i].y() / kThickness)), 0, 0);
  return w;
}

// The amplitude of the mode, least squares over the particles far from the
// x faces (whose traction the mode does not satisfy) and the z faces.
double amplitude(const World& w) {
  double vc = 0, cc = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const Vec3& x = w.particles.position[i];
    if (std::abs(x.x() - kWidth / 2) > 0.03 || std::abs(x.z() - kWidth / 2) > 0.03) continue;
    const double c = std::cos(kPi * x.y() / kThickness);
    vc += w.particles.velocity[i].x() * c;
    cc += c * c;
  }
  return vc / cc;
}

Vec3d momentum(const World& w) {
  Vec3d sum = Vec3d::Zero();
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    sum += double(w.particles.mass[i]) * w.particles.velocity[i].cast<double>();
  return sum;
}

}  // namespace

// The operator's shear response on the particles' starting lattice, against
// the continuum's: sum_j V_j x^2 y^2 W'(r) / r^3 over a cubic lattice of
// spacing dx, over its integral -1/5 (with V_j = 1 / sum W, as the density
// sum gives). The kernel's support of 2 dx is too few points for this fourth
// moment: 0.711, so the Laplacian diffuses shear 29 % slower than nu
// (docs/model.md, "Viscosity"). It depends on h_s / dx, not on dx.
double latticeShearFactor(const CubicSplineKernel& kernel, double dx) {
  double density = 0, moment = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const Vec3 x(Real(i * dx), Real(j * dx), Real(k * dx));
        const Real r = x.norm();
        density += double(kernel.value(r));
        if (r > 0) moment += double(x.x() * x.x() * x.y() * x.y() * kernel.derivativeOverR(r) / (r * r));
      }
  return (moment / density) / (-1.0 / 5.0);
}

// Both solvers decay the mode over one decay time tau = L^2 / (nu pi^2) =
// 25 ms at the rate the discrete operator predicts: nu (pi/L)^2 times the
// lattice factor above, and for backward Euler log(1 + lambda dt) / dt. The
// explicit solver runs at its limit, 0.125 h^2/nu = 0.31 ms; the implicit one
// at 2.5 ms, 8 times that, in a fifth of the steps or fewer. Tolerance 10 %:
// the kernel is truncated within one support radius of the free faces, 2 of
// the 10 layers, where the operator is weaker still.
TEST(Viscosity, ShearWaveDecaysAtTheOperatorsRate) {
  const double lambda = kNu * kPi * kPi / (kThickness * kThickness);
  const double tau = 1 / lambda;
  std::uint64_t steps[2] = {0, 0};
  int k = 0;
  for (const auto& [solver, dt] : {std::pair<const char*, double>{"explicit", 1.0}, {"implicit", 0.0025}}) {
    World w = shearSlab(solver, dt);
    const double factor = latticeShearFactor(w.kernel, double(w.params.spacing));
    const double a0 = amplitude(w);
    const Vec3d p0 = momentum(w);
    double scale = 0;  // sum m |v|: the momentum's scale
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      scale += double(w.particles.mass[i]) * double(w.particles.velocity[i].norm());
    advanceTo(w, tau);
    const double rate = -std::log(amplitude(w) / a0) / tau;
    const bool implicit = std::string(solver) == "implicit";
    const double predicted = implicit ? std::log1p(factor * lambda * dt) / dt : factor * lambda;
    std::printf("%s: %llu steps, amplitude %.4g -> %.4g m/s, rate %.4g 1/s; predicted %.4g (lattice factor %.3f, "
                "continuum %.4g); %llu CG iterations\n",
                solver, (unsigned long long)w.steps, a0, amplitude(w), rate, predicted, factor, lambda,
                (unsigned long long)w.viscosityIterations);
    EXPECT_NEAR(rate / predicted, 1.0, 0.10) << solver;
    // Internal forces only: the momentum stays, to float rounding and the solver's tolerance.
    EXPECT_LT((momentum(w) - p0).norm(), 1e-5 * scale) << solver;
    steps[k++] = w.steps;
  }
  EXPECT_LE(5 * steps[1], steps[0]);
}

// Same scene, same bits with 1 and 2 threads: the solver's dot products
// are summed in a fixed order.
TEST(Viscosity, ImplicitIdenticalWithOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    World w = shearSlab("implicit", 0.0025);
    advanceTo(w, 0.01);
    omp_set_num_threads(omp_get_num_procs());
    return encodeCheckpoint(w, 1);
  };
  EXPECT_TRUE(run(1) == run(2));
}

// Viscosity per phase (core/material.h, pairViscosity): the mean within a
// phase, the smaller across phases.
TEST(Viscosity, PairViscosityIsTheMeanWithinAPhaseAndTheSmallerAcross) {
  EXPECT_FLOAT_EQ(pairViscosity(Real(1e-6), false, Real(3e-6), false), Real(2e-6));
  EXPECT_FLOAT_EQ(pairViscosity(Real(1e-3), true, Real(3e-3), true), Real(2e-3));
  EXPECT_FLOAT_EQ(pairViscosity(Real(1e-6), false, Real(3e-3), true), Real(1e-6));
  EXPECT_FLOAT_EQ(pairViscosity(Real(3e-3), true, Real(1e-6), false), Real(1e-6));
}

// Free water sliding at 0.1 m/s over a bed of mud (S = 1, 5 Pa s, so
// nu = 3.1e-3 m^2/s, 3100 times water's) feels the viscosity of water: the
// viscous drag on its bottom layer is the same as over a bed of still water
// (within 10 %; both beds have particles of the same volume). With the pair
// mean it would be 1500 times larger.
TEST(Viscosity, FreeWaterNextToMudKeepsItsOwnViscosity) {
  auto bottomLayerDrag = [](const std::string& bed, bool mud) {
    std::vector<std::string> overrides = {"bodies.1.box.min=[0.03,0.03,0]", "materials.sand=" + bed};
    if (mud) overrides.push_back("bodies.0.saturation=1");
    World w = test::loadWorld("tests/data/soak.json", overrides);
    ParticleStore& ps = w.particles;
    for (std::size_t i = 0; i < ps.size(); ++i)
      ps.velocity[i] = ps.material[i] == MaterialIndex(w.params.waterMaterial) ? Vec3(Real(0.1), 0, 0) : Vec3::Zero();
    for (auto& stage : w.stages)  // the neighbours, and the density the viscosity divides by
      if (std::string(stage->name()) == "neighbours" || std::string(stage->name()) == "density") stage->run(w, Real(1e-4));
    computeNonPressureAccelerations(ps, w.fluidNeighbours, w.boundary, w.boundaryNeighbours, w.materials,
                                    {Vec3::Zero(), w.params.smoothingLength, w.params.speedOfSound, 0, true});
    double drag = 0;
    int count = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.material[i] == MaterialIndex(w.params.waterMaterial) && ps.position[i][1] < 0.035 &&
          ps.position[i][0] > 0.04 && ps.position[i][0] < 0.06) {
        drag -= ps.acceleration[i][0];
        ++count;
      }
    EXPECT_GT(count, 0);
    return drag / count;
  };
  const double overMud = bottomLayerDrag(R"({"type":"sand","density":1600,"mudViscosity":5})", true);
  const double overWater = bottomLayerDrag(R"({"type":"fluid","density":1000})", false);
  RecordProperty("dragOverMud", test::figure(overMud));
  RecordProperty("dragOverWater", test::figure(overWater));
  EXPECT_GT(overWater, 0);
  EXPECT_NEAR(overMud / overWater, 1.0, 0.1);
}

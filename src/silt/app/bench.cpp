#include "silt/app/bench.h"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "silt/scene/scene_parser.h"
#include "silt/sim/step.h"
#include "silt/sim/world.h"

namespace silt {
namespace {

// A cube of water at rest in a closed tank twice its height: about
// `particles` particles, 30-40 neighbours each.
Scene benchScene(int particles) {
  Scene s;
  s.file = "(bench)";
  const double dx = 0.01;
  const int side = int(std::round(std::cbrt(double(particles))));
  const double length = side * dx;
  s.simulation.particleSpacing = dx;
  s.simulation.speedOfSound = 10 * std::sqrt(2 * 9.81 * length);
  s.domainMin = Vec3d(-0.1, -0.1, -0.1);
  s.domainMax = Vec3d(length + 0.1, 2 * length + 0.1, length + 0.1);
  MaterialSpec water;
  water.name = "water";
  s.materials.push_back(water);
  BodySpec body;
  body.shape.kind = ShapeSpec::Kind::Box;
  body.shape.min = Vec3d(0, 0, 0);
  body.shape.max = Vec3d(length, length, length);
  s.bodies.push_back(body);
  BoundarySpec tank;
  tank.shape.kind = ShapeSpec::Kind::Box;
  tank.shape.min = Vec3d(-0.5 * dx, -0.5 * dx, -0.5 * dx);
  tank.shape.max = Vec3d(length + 0.5 * dx, 2 * length, length + 0.5 * dx);
  s.boundaries.push_back(tank);
  return s;
}

nlohmann::ordered_json stageSeconds(const StageTimes& t) {
  return {{"neighbours", t.neighbours}, {"porous", t.porous},           {"density", t.density},
          {"forces", t.forces},         {"viscosity", t.viscosity},   {"pressure", t.pressure},     {"granular", t.granular},       {"integration", t.integration},
          {"emission", t.emission}};
}

}  // namespace

int runSceneBench(const BenchOptions& options) {
  const Scene scene = loadScene(options.sceneFile, options.sets);
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  std::printf("silt bench: %s from t = %g s for %g s simulated, %s precision\n", options.sceneFile.c_str(),
              options.from, options.segment, sizeof(Real) == 4 ? "float" : "double");
  for (int threads : options.threads) {
    omp_set_num_threads(threads);
    World world = buildWorld(scene);
    advanceTo(world, options.from);
    world.times = StageTimes{};
    const std::uint64_t stepsBefore = world.steps, particleStepsBefore = world.particleSteps;
    const auto boundBefore = world.stepsBoundBy;
    const std::uint64_t viscosityBefore = world.viscosityIterations, densityBefore = world.densityIterations;
    const std::size_t particlesBefore = world.particles.size();
    const double start = omp_get_wtime();
    advanceTo(world, options.from + options.segment);
    const double wall = omp_get_wtime() - start;
    const double perFrame = wall / (options.segment * 30);
    const double rate = double(world.particleSteps - particleStepsBefore) / wall;
    const std::uint64_t steps = world.steps - stepsBefore;
    std::printf("threads %d: %zu -> %zu particles, %llu steps in %.2f s: %.2f s per frame (1/30 s), "
                "%.3f M particle-steps/s\n  %s\n",
                threads, particlesBefore, world.particles.size(), (unsigned long long)steps, wall, perFrame,
                rate * 1e-6, describeStageSplit(world.times).c_str());
    // Which limit chose the steps: what a larger step must first lift.
    nlohmann::ordered_json boundBy = nlohmann::ordered_json::object();
    std::string bound;
    for (std::size_t k = 0; k < boundBefore.size(); ++k) {
      const std::uint64_t count = world.stepsBoundBy[k] - boundBefore[k];
      boundBy[kStepLimitNames[k]] = count;
      if (count > 0) bound += (bound.empty() ? "" : ", ") + std::string(kStepLimitNames[k]) + " " + std::to_string(count);
    }
    std::printf("  steps bound by: %s; %llu density, %llu viscosity iterations\n", bound.c_str(),
                (unsigned long long)(world.densityIterations - densityBefore),
                (unsigned long long)(world.viscosityIterations - viscosityBefore));
    const StageTimes& t = world.times;
    results.push_back({{"scene", options.sceneFile},
                       {"threads", threads},
                       {"particles", world.particles.size()},
                       {"steps", steps},
                       {"seconds", wall},
                       {"secondsPerFrame", perFrame},
                       {"particleStepsPerSecond", rate},
                       {"stepsBoundBy", boundBy},
                       {"densityIterations", world.densityIterations - densityBefore},
                       {"viscosityIterations", world.viscosityIterations - viscosityBefore},
                       {"stageSeconds", stageSeconds(t)}});
  }
  if (!options.jsonFile.empty()) std::ofstream(options.jsonFile) << results.dump(2) << "\n";
  return 0;
}

int runBench(const BenchOptions& options) {
  if (!options.sceneFile.empty()) return runSceneBench(options);
  const Scene scene = benchScene(options.particles);
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  std::printf("silt bench: WCSPH water block in a tank, %s precision\n", sizeof(Real) == 4 ? "float" : "double");
  double baseline = 0;
  for (int threads : options.threads) {
    omp_set_num_threads(threads);
    World world = buildWorld(scene);
    for (int k = 0; k < options.warmupSteps; ++k) step(world, chooseTimeStep(world));
    world.times = StageTimes{};
    const std::uint64_t before = world.particleSteps;
    const double start = omp_get_wtime();
    for (int k = 0; k < options.steps; ++k) step(world, chooseTimeStep(world));
    const double wall = omp_get_wtime() - start;
    const double rate = double(world.particleSteps - before) / wall;
    if (baseline == 0) baseline = rate;
    const double neighbours = double(world.fluidNeighbours.totalPairs()) / double(world.particles.size()) - 1;
    const StageTimes& t = world.times;
    std::printf(
        "threads %d: %zu particles, %.1f neighbours each, %d steps in %.3f s: %.3f M particle-steps/s "
        "(%.2fx of the first)\n  per step: %.2f ms = %s\n",
        threads, world.particles.size(), neighbours, options.steps, wall, rate * 1e-6, rate / baseline,
        1e3 * wall / options.steps, describeStageSplit(t).c_str());
    results.push_back({{"threads", threads},
                       {"particles", world.particles.size()},
                       {"neighboursPerParticle", neighbours},
                       {"steps", options.steps},
                       {"seconds", wall},
                       {"particleStepsPerSecond", rate},
                       {"stageSeconds", stageSeconds(t)}});
  }
  if (!options.jsonFile.empty()) std::ofstream(options.jsonFile) << results.dump(2) << "\n";
  return 0;
}

}  // namespace silt

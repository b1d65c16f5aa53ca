#include "silt/app/bench.h"

#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "silt/api/simulation.h"
#include "silt/scene/scene_parser.h"
#include "silt/sim/step.h"
#include "silt/sim/world.h"

namespace silt {
namespace {

// A cube of water of about `particles` particles (Δx = 1 cm) with its corner
// at the origin, in a box tank from tankMin to (stretch, 2, 1) times its side;
// the domain 10 cm larger on every side.
Scene waterCubeInTank(int particles, const char* name, double stretch, const Vec3d& tankMin) {
  Scene s;
  s.file = name;
  const double dx = 0.01;
  const int side = int(std::round(std::cbrt(double(particles))));
  const double length = side * dx;
  s.simulation.particleSpacing = dx;
  s.domainMin = Vec3d(-0.1, -0.1, -0.1);
  s.domainMax = Vec3d(stretch * length + 0.1, 2 * length + 0.1, length + 0.1);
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
  tank.shape.min = tankMin;
  tank.shape.max = Vec3d(stretch * length - tankMin.x(), 2 * length, length - tankMin.z());
  s.boundaries.push_back(tank);
  return s;
}

// The water block: the cube at rest in a closed tank twice its height, 30-40
// neighbours a particle.
Scene benchScene(int particles) {
  const double dx = 0.01;
  Scene s = waterCubeInTank(particles, "(bench)", 1, Vec3d(-0.5 * dx, -0.5 * dx, -0.5 * dx));
  const double length = s.bodies[0].shape.max.y();
  s.simulation.speedOfSound = 10 * std::sqrt(2 * 9.81 * length);
  return s;
}

// The dam break: the cube at one end of a tank 3.2 times its side long, 2
// sides high, open at the top, with PLY frames at 30 fps, as a user's shot.
Scene damBreakScene(int particles) {
  Scene s = waterCubeInTank(particles, "(bench dam break)", 3.2, Vec3d(0, 0, 0));
  s.boundaries[0].openFaces = {"+y"};
  s.output.fps = 30;
  s.output.formats = {"ply"};
  return s;
}

nlohmann::ordered_json stageSeconds(const StageTimes& t) {
  return {{"neighbours", t.neighbours}, {"porous", t.porous},         {"density", t.density},
          {"forces", t.forces},         {"viscosity", t.viscosity},   {"pressure", t.pressure},
          {"granular", t.granular},     {"integration", t.integration}, {"emission", t.emission}};
}

StageTimes since(const StageTimes& now, const StageTimes& before) {
  StageTimes d;
  d.neighbours = now.neighbours - before.neighbours;
  d.porous = now.porous - before.porous;
  d.density = now.density - before.density;
  d.forces = now.forces - before.forces;
  d.viscosity = now.viscosity - before.viscosity;
  d.pressure = now.pressure - before.pressure;
  d.granular = now.granular - before.granular;
  d.integration = now.integration - before.integration;
  d.emission = now.emission - before.emission;
  return d;
}

// The iterations of every iterative solve, summed over the steps so far.
struct SolverIterations {
  std::uint64_t density = 0, divergence = 0, viscosity = 0, granular = 0, porePressure = 0;
  SolverIterations operator-(const SolverIterations& before) const {
    return {density - before.density, divergence - before.divergence, viscosity - before.viscosity,
            granular - before.granular, porePressure - before.porePressure};
  }
};

SolverIterations solverIterations(const World& world) {
  return {world.densityIterations, world.divergenceIterations, world.viscosityIterations, world.granularIterations,
          world.porePressureIterations};
}

// One timed segment of a real run: Simulation::run writes its frames,
// stats.jsonl and checkpoints into dir, as `silt run` does.
nlohmann::ordered_json benchSegment(const Scene& base, const BenchOptions& options, int threads) {
  Scene scene = base;
  scene.simulation.endTime = options.from + options.segment;

  Simulation simulation(scene);
  simulation.setThreads(threads);
  simulation.advanceTo(options.from);
  const World& world = simulation.world();
  const double timeBefore = world.time;
  const StageTimes timesBefore = world.times;
  const std::uint64_t stepsBefore = world.steps;
  const auto boundBefore = world.stepsBoundBy;
  const SolverIterations iterationsBefore = solverIterations(world);
  const std::size_t particlesBefore = world.particles.size();

  const bool temporary = options.outputDir.empty();
  const std::filesystem::path dir =
      temporary ? std::filesystem::temp_directory_path() / ("silt_bench_" + std::to_string(getpid()))
                : std::filesystem::path(options.outputDir);
  if (temporary) std::filesystem::remove_all(dir);
  RunOptions run;
  run.preview = false;
  const RunSummary summary = simulation.run(dir.string(), run);
  if (temporary) std::filesystem::remove_all(dir);

  const double wall = summary.wallSeconds;
  const StageTimes t = since(world.times, timesBefore);
  const double output = std::max(0.0, wall - t.total());
  // A run ends on its last frame time, so that is where the segment ends.
  const double simulated = world.time - timeBefore;
  const double perFrame = wall / (simulated * 30);
  const double rate = double(summary.particleSteps) / wall;
  const std::uint64_t steps = world.steps - stepsBefore;
  const int frames = summary.lastFrame + 1 - int(std::ceil(options.from * scene.output.fps - 1e-9));
  std::printf("threads %d: %zu -> %zu particles, %.4g s simulated in %llu steps, %d frames, in %.2f s: %.2f s per "
              "frame (1/30 s), %.3f M particle-steps/s\n  %s, output %.0f%%\n",
              threads, particlesBefore, world.particles.size(), simulated, (unsigned long long)steps, frames, wall,
              perFrame,
              rate * 1e-6, describeStageSplit(t).c_str(), 100 * output / wall);
  // Which limit chose the steps: what a larger step must first lift.
  nlohmann::ordered_json boundBy = nlohmann::ordered_json::object();
  std::string bound;
  for (std::size_t k = 0; k < boundBefore.size(); ++k) {
    const std::uint64_t count = world.stepsBoundBy[k] - boundBefore[k];
    boundBy[kStepLimitNames[k]] = count;
    if (count > 0) bound += (bound.empty() ? "" : ", ") + std::string(kStepLimitNames[k]) + " " + std::to_string(count);
  }
  std::printf("  stages: %s\n", describeStages(world.stages).c_str());
  // Every iterative solve's count, so that a profile shows which solve a step's time went to.
  const SolverIterations iterations = solverIterations(world) - iterationsBefore;
  std::printf("  steps bound by: %s; iterations: %llu density, %llu divergence, %llu viscosity, %llu granular, %llu "
              "pore pressure\n",
              bound.c_str(), (unsigned long long)iterations.density, (unsigned long long)iterations.divergence,
              (unsigned long long)iterations.viscosity, (unsigned long long)iterations.granular,
              (unsigned long long)iterations.porePressure);
  nlohmann::ordered_json stages = stageSeconds(t);
  stages["output"] = output;
  return {{"scene", scene.file},
          {"threads", threads},
          {"particles", world.particles.size()},
          {"steps", steps},
          {"frames", frames},
          {"simulatedSeconds", simulated},
          {"seconds", wall},
          {"secondsPerFrame", perFrame},
          {"particleStepsPerSecond", rate},
          {"stepsBoundBy", boundBy},
          {"densityIterations", iterations.density},
          {"divergenceIterations", iterations.divergence},
          {"viscosityIterations", iterations.viscosity},
          {"granularIterations", iterations.granular},
          {"porePressureIterations", iterations.porePressure},
          {"stageSeconds", stages}};
}

int runBlockBench(const BenchOptions& options);

}  // namespace

int runBench(const BenchOptions& options) {
  if (options.block) return runBlockBench(options);
  Scene scene;
  if (options.sceneFile.empty()) {
    // The dam break takes --set as a scene file does: through its run.json form.
    scene = damBreakScene(options.particles);
    if (!options.sets.empty()) {
      OrderedJson document = sceneToJson(scene);
      for (const auto& assignment : options.sets) applyOverride(document, assignment, scene.file);
      scene = parseScene(document, scene.file);
    }
  } else {
    scene = loadScene(options.sceneFile, options.sets);
  }
  const FrameSchedule schedule{scene.output.fps, options.from + options.segment};
  if (schedule.timeOf(schedule.frameCount() - 1) <= options.from)
    throw SceneError(scene.file + ": --from " + std::to_string(options.from) + " --segment " +
                     std::to_string(options.segment) + " holds no frame time after --from (output.fps = " +
                     std::to_string(scene.output.fps) + "); a run ends on its last frame, so give a longer --segment");
  std::printf("silt bench: %s from t = %g s for %g s simulated, as silt run runs it, %s precision\n",
              scene.file.c_str(), options.from, options.segment, sizeof(Real) == 4 ? "float" : "double");
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (int threads : options.threads) {
    results.push_back(benchSegment(scene, options, threads));
    const double rate = results.back()["particleStepsPerSecond"], first = results.front()["particleStepsPerSecond"];
    if (results.size() > 1) std::printf("  %.2fx the rate with %d threads\n", rate / first, options.threads.front());
  }
  if (!options.jsonFile.empty()) std::ofstream(options.jsonFile) << results.dump(2) << "\n";
  return 0;
}

namespace {

int runBlockBench(const BenchOptions& options) {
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

}  // namespace

}  // namespace silt

#include <cmath>
#include <cstdio>

#include "silt/boundary/sampling.h"
#include "silt/boundary/wall_guard.h"
#include "silt/fluid/tait.h"
#include "silt/porous/darcy.h"
#include "silt/scene/fill.h"
#include "silt/scene/memory_estimate.h"
#include "silt/scene/scene_parser.h"
#include "silt/sim/settle.h"
#include "silt/sim/world.h"

namespace silt {
namespace {

std::vector<Vec3d> sampleBody(const ShapeSpec& shape, double dx) {
  switch (shape.kind) {
    case ShapeSpec::Kind::Box: return fillBox(shape.min, shape.max, dx);
    case ShapeSpec::Kind::Sphere: return fillSphere(shape.center, shape.radius, dx);
    case ShapeSpec::Kind::Mesh: {
      TriangleMesh mesh = readMesh(shape.meshPath);
      transformMesh(mesh, shape.transform);
      return fillMesh(mesh, dx);
    }
    case ShapeSpec::Kind::Plane: break;
  }
  return {};
}

// Boundary samples with their volumes; 0 = computed by the Akinci formula.
VolumeSamples sampleBoundary(const BoundarySpec& spec, const Scene& scene, double dx) {
  const ShapeSpec& shape = spec.shape;
  auto surface = [](std::vector<Vec3d> points) {
    VolumeSamples s;
    s.volumes.assign(points.size(), 0.0);
    s.points = std::move(points);
    return s;
  };
  switch (shape.kind) {
    case ShapeSpec::Kind::Box: return sampleBoxContainer(shape.min, shape.max, dx, spec.openFaces, spec.slipFaces,
                                                          spec.drainFaces);
    case ShapeSpec::Kind::Sphere: return surface(sampleSphereSurface(shape.center, shape.radius, dx));
    case ShapeSpec::Kind::Plane:
      return surface(samplePlane(shape.point, shape.normal, scene.domainMin, scene.domainMax, dx));
    case ShapeSpec::Kind::Mesh: {
      TriangleMesh mesh = readMesh(shape.meshPath);
      transformMesh(mesh, shape.transform);
      return surface(sampleMeshSurface(mesh, dx));
    }
  }
  return {};
}

// The expected maximum speed when the scene gives none: free fall from the
// highest fluid point to the domain floor (sqrt(2 g H), BT07 sec. 4), or the
// fastest body or emitter, whichever is larger.
double estimateMaxSpeed(const Scene& scene, const ParticleStore& particles) {
  const Vec3d g = scene.simulation.gravity;
  const double gMag = g.norm();
  const Vec3d down = gMag > 0 ? Vec3d(g / gMag) : Vec3d(0, -1, 0);
  // Height above the lowest corner of the domain along gravity.
  double floor = 1e300;
  for (int c = 0; c < 8; ++c) {
    const Vec3d corner((c & 1) ? scene.domainMax[0] : scene.domainMin[0], (c & 2) ? scene.domainMax[1] : scene.domainMin[1],
                       (c & 4) ? scene.domainMax[2] : scene.domainMin[2]);
    floor = std::min(floor, -down.dot(corner));
  }
  double highest = floor, speed = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    highest = std::max(highest, -down.dot(particles.position[i].cast<double>()));
    speed = std::max(speed, double(particles.velocity[i].norm()));
  }
  for (const auto& e : scene.emitters) {
    const Vec3d top = e.kind == EmitterSpec::Kind::Jet ? e.center : Vec3d(e.boxMax);
    highest = std::max(highest, -down.dot(top));
    speed = std::max(speed, e.kind == EmitterSpec::Kind::Jet ? e.speed : e.dropVelocity.norm());
  }
  const double fall = std::sqrt(2 * gMag * std::max(0.0, highest - floor));
  return std::max(0.1, std::sqrt(speed * speed + fall * fall));
}

}  // namespace

World buildWorld(const Scene& sceneIn, bool settle) {
  World world;
  world.scene = sceneIn;
  Scene& scene = world.scene;
  const SimulationSpec& sim = scene.simulation;
  const double dx = sim.particleSpacing;

  // Refuse before allocating what the machine cannot hold.
  const MemoryEstimate need = estimateMemory(scene);
  const double have = physicalMemoryBytes();
  if (have > 0 && need.bytes > have) {
    char message[512];
    std::snprintf(message, sizeof message,
                  "%s: simulation.particleSpacing = %g m needs about %.1f GiB (%.3g particles, %.3g wall samples), "
                  "more than this machine's %.1f GiB; use a larger simulation.particleSpacing (memory grows as "
                  "1/dx^3) or a smaller domain, bodies or emitters",
                  scene.file.c_str(), dx, need.bytes / (1 << 30), need.particles, need.boundarySamples,
                  have / (1 << 30));
    throw SceneError(message);
  }

  SimulationParams& p = world.params;
  p.spacing = Real(dx);
  p.supportRadius = Real(2 * dx);  // docs/model.md
  p.smoothingLength = Real(dx);
  p.gravity = sim.gravity.cast<Real>();
  p.cfl = Real(sim.cfl);
  p.maxTimeStep = Real(sim.maxTimeStep);
  p.minTimeStep = Real(sim.minTimeStep);
  p.maxDensityError = Real(sim.maxDensityError);
  p.xsph = Real(sim.xsph);
  p.artificialViscosity = Real(sim.artificialViscosity);
  p.reorderEvery = sim.reorderEvery;
  p.domainMin = scene.domainMin.cast<Real>();
  p.domainMax = scene.domainMax.cast<Real>();
  world.kernel = CubicSplineKernel(p.supportRadius);

  const std::size_t materialCount = scene.materials.size();
  world.ledger.emittedCount.assign(materialCount, 0);
  world.ledger.blockedCount.assign(materialCount, 0);
  world.ledger.removedCount.assign(materialCount, 0);
  world.ledger.emittedMass.assign(materialCount, 0);
  world.ledger.removedMass.assign(materialCount, 0);
  world.ledger.initialMass.assign(materialCount, 0);

  // The pore fluid is the scene's first fluid material (water if none).
  p.waterDensity = 1000;
  p.waterViscosity = Real(1e-3);
  p.waterMaterial = -1;
  for (std::size_t k = 0; k < scene.materials.size(); ++k)
    if (const MaterialSpec& m = scene.materials[k]; m.type == "fluid") {
      p.waterMaterial = int(k);
      p.waterDensity = Real(m.density);
      p.waterViscosity = Real(std::max(1e-6, m.density * m.viscosity));
      break;
    }
  p.bulkVolume = Real(dx * dx * dx);
  p.minFluidMass = Real(sim.minFluidMass * p.waterDensity * dx * dx * dx);

  // Bodies, as lattices; the points outside the domain are dropped here, and
  // the points inside count as the initial mass.
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const BodySpec& body = scene.bodies[k];
    const double mass = scene.materials[body.material].density * dx * dx * dx;
    std::size_t added = 0;
    for (const Vec3d& x : sampleBody(body.shape, dx)) {
      if ((x.array() < scene.domainMin.array()).any() || (x.array() > scene.domainMax.array()).any()) continue;
      const MaterialSpec& spec = scene.materials[body.material];
      const double stored = body.saturation * p.waterDensity * spec.porosity * dx * dx * dx;
      world.particles.add(x.cast<Real>(), body.velocity.cast<Real>(), Real(mass + stored), body.material);
      world.particles.storedWater.back() = stored;
      world.ledger.initialMass[body.material] += Real(mass + stored);
      world.ledger.initialStoredWater += stored;
      ++added;
    }
    if (added == 0)
      throw SceneError(scene.file + ": bodies[" + std::to_string(k) +
                       "]: found a shape that holds no particle inside the domain at particleSpacing " +
                       std::to_string(dx) + "; expected a shape larger than the spacing, inside the domain");
  }

  // Speed of sound: c = 10 v_max keeps the density error near 1 % (docs/model.md).
  if (scene.simulation.speedOfSound <= 0) {
    if (scene.simulation.expectedMaxSpeed <= 0)
      scene.simulation.expectedMaxSpeed = estimateMaxSpeed(scene, world.particles);
    scene.simulation.speedOfSound = 10 * scene.simulation.expectedMaxSpeed;
  }
  p.speedOfSound = Real(scene.simulation.speedOfSound);
  {
    PressureSolverSettings solver;
    solver.method = scene.simulation.pressureSolver;
    solver.speedOfSound = p.speedOfSound;
    solver.densityTolerance = Real(scene.simulation.densityTolerance);
    solver.divergenceTolerance = Real(scene.simulation.divergenceTolerance);
    solver.maxIterations = scene.simulation.maxPressureIterations;
    solver.acceleration = scene.simulation.pressureAcceleration;
    world.pressureSolver = makePressureSolver(solver);
  }
  {
    ViscositySolverSettings solver;
    solver.method = scene.simulation.viscositySolver;
    solver.tolerance = Real(scene.simulation.viscosityTolerance);
    solver.maxIterations = scene.simulation.maxViscosityIterations;
    world.viscositySolver = makeViscositySolver(solver);
  }
  world.plasticSettings.tolerance = Real(scene.simulation.granularTolerance);
  world.plasticSettings.maxIterations = scene.simulation.granularIterations;
  world.plasticSettings.accelerate = scene.simulation.granularAcceleration == "nesterov";
  world.jointPlasticSolve =
      scene.simulation.granularCoupling == "joint" && world.pressureSolver->correctsDensity();
  world.interphaseDrag = scene.simulation.interphaseDrag == "darcyForchheimer" ? InterphaseDragLaw::darcyForchheimer
                         : scene.simulation.interphaseDrag == "bedShear"       ? InterphaseDragLaw::bedShear
                                                                               : InterphaseDragLaw::none;
  world.effectiveStress = scene.simulation.effectiveStress == "terzaghi";
  world.porePressureSettings.tolerance = Real(scene.simulation.porePressureTolerance);
  world.porePressureSettings.maxIterations = scene.simulation.porePressureIterations;

  for (const auto& m : scene.materials) {
    MaterialParams mp;
    mp.restDensity = Real(m.density);
    mp.kinematicViscosity = Real(m.viscosity);
    mp.taitStiffness = Real(m.density * scene.simulation.speedOfSound * scene.simulation.speedOfSound / kTaitExponent);
    mp.particleMass = Real(m.density * dx * dx * dx);
    mp.isSand = m.type == "sand";
    const double tanAngle = std::tan(m.frictionAngle * kPi / 180);
    mp.frictionCoefficient = mp.isSand ? Real(std::sqrt(3.0) * tanAngle) : Real(0);
    if (mp.isSand) {
      mp.law = SaturationLaw{Real(std::sqrt(3.0) * m.cohesionDry), Real(std::sqrt(3.0) * m.cohesionWet),
                             Real(m.idealSaturation), Real(m.mudViscosity)};
      mp.law.liquefies = !world.effectiveStress;  // Terzaghi's p_w weakens saturated sand in its place
      mp.porosity = Real(m.porosity);
      mp.permeability = Real(m.permeability);
      mp.bedFriction = Real(m.bedFriction);
      mp.grainDiameter = Real(m.grainDiameter);
      mp.capillaryPressure = Real(m.capillaryPressure);
      // A rate per water particle soaks a contact layer about dx thick, so the
      // flux per unit area goes as k_abs dx; u_abs / dx keeps it fixed.
      mp.absorptionRate = Real(m.absorptionSpeed > 0 ? m.absorptionSpeed / dx : m.absorptionRate);
      mp.oversaturationPressure = Real(m.oversaturationPressure);
      mp.emissionThreshold = Real(m.emissionThreshold);
    }
    mp.clusterRange = Real(m.clusterRange * 2 * dx);
    world.hasSand = world.hasSand || mp.isSand;
    world.plasticSand = world.plasticSand || (mp.isSand && m.granularModel == "druckerPrager");
    world.materials.push_back(mp);
  }

  for (const auto& b : scene.boundaries) {
    const VolumeSamples samples = sampleBoundary(b, scene, dx);
    for (std::size_t k = 0; k < samples.points.size(); ++k) {
      world.boundary.position.push_back(samples.points[k].cast<Real>());
      world.boundary.volume.push_back(Real(samples.volumes[k]));
      const bool slip = !samples.slip.empty() && samples.slip[k];
      world.boundary.friction.push_back(slip ? Real(0) : Real(b.friction));
      world.boundary.sandFriction.push_back(slip ? Real(0) : Real(b.sandFriction));
      world.boundary.stickiness.push_back(slip ? Real(0) : Real(b.stickiness));
      world.hasStickyWalls = world.hasStickyWalls || b.stickiness > 0;
      const bool drain = !samples.drain.empty() && samples.drain[k];
      world.boundary.drain.push_back(drain ? 1 : 0);
      world.boundary.drainPoint.push_back(drain ? samples.drainPoint[k].cast<Real>() : world.boundary.position.back());
      world.boundary.anyDrain = world.boundary.anyDrain || drain;
    }
  }
  finalizeBoundary(world.boundary, world.kernel, p.domainMin, p.domainMax - p.domainMin);
  world.wallGuards = buildWallGuards(scene, world.particles.position, dx, p.supportRadius);

  for (std::size_t k = 0; k < scene.emitters.size(); ++k)
    world.emitters.push_back(makeEmitter(scene.emitters[k], dx, std::uint64_t(sim.seed), k));
  // Saturation, cohesion, friction and viscosity from the initial stored water, so frame 0 shows them.
  updateMaterialLaws(world.particles, world.materials, p.waterDensity, p.bulkVolume);
  // The bodies at rest under their weight, as the pressure solver starts from it.
  world.pressureSolver->prepareStart(world.particles, world.boundary.position, p.gravity, p.spacing, world.materials);
  world.stages = buildStages(world);
  if (settle) silt::settle(world, scene.simulation.settleTime);
  return world;
}

}  // namespace silt

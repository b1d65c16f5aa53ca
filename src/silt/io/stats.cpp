#include "silt/io/stats.h"

#include <cmath>

namespace silt {

nlohmann::ordered_json frameStats(const World& world, int frame, double wallSeconds) {
  const ParticleStore& ps = world.particles;
  const std::size_t materialCount = world.materials.size();
  std::vector<std::uint64_t> count(materialCount, 0);
  std::vector<double> mass(materialCount, 0);
  double kinetic = 0, errorSum = 0, errorMax = 0;
  // Serial, in storage order: the same sums for any thread count.
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const MaterialIndex m = ps.material[i];
    ++count[m];
    mass[m] += ps.mass[i];
    kinetic += 0.5 * double(ps.mass[i]) * double(ps.velocity[i].squaredNorm());
    const double error = std::max(0.0, double(compression(ps.density[i], world.materials[m], ps.mass[i])));
    errorSum += error;
    errorMax = std::max(errorMax, error);
  }
  nlohmann::ordered_json j;
  j["time"] = world.time;
  j["frame"] = frame;
  j["steps"] = world.steps;
  j["dt"] = world.lastTimeStep;
  j["wall"] = wallSeconds;
  j["particles"] = ps.size();
  nlohmann::ordered_json materials = nlohmann::ordered_json::object();
  std::uint64_t removed = 0;
  for (std::size_t m = 0; m < materialCount; ++m) {
    materials[world.scene.materials[m].name] = {
        {"count", count[m]},
        {"mass", mass[m]},
        {"initialMass", world.ledger.initialMass[m]},
        {"emittedCount", world.ledger.emittedCount[m]},
        {"emittedMass", world.ledger.emittedMass[m]},
        {"blockedCount", world.ledger.blockedCount[m]},
        {"removedCount", world.ledger.removedCount[m]},
        {"removedMass", world.ledger.removedMass[m]}};
    removed += world.ledger.removedCount[m];
  }
  j["materials"] = materials;
  j["densityErrorMean"] = ps.size() ? errorSum / double(ps.size()) : 0.0;
  j["densityErrorMax"] = errorMax;
  j["kineticEnergy"] = kinetic;
  // Iterations summed over all steps so far (the mean per step over a frame is
  // the difference of two frames over their difference in steps), and the last step's.
  const PressureSolveReport& last = world.pressureReport;
  j["pressureSolver"] = {{"method", world.pressureSolver ? world.pressureSolver->name() : ""},
                         {"densityIterations", world.densityIterations},
                         {"divergenceIterations", world.divergenceIterations},
                         {"lastStep",
                          {{"densityIterations", last.densityIterations},
                           {"divergenceIterations", last.divergenceIterations},
                           {"densityError", last.densityError},
                           {"divergenceError", last.divergenceError}}}};
  j["viscositySolver"] = {{"method", world.viscositySolver ? world.viscositySolver->name() : ""},
                          {"iterations", world.viscosityIterations},
                          {"lastStep",
                           {{"iterations", world.viscosityReport.iterations},
                            {"residual", world.viscosityReport.residual}}}};
  j["granularSolver"] = {{"iterations", world.granularIterations},
                         {"lastStep",
                          {{"iterations", world.plasticReport.iterations},
                           {"residual", world.plasticReport.residual},
                           {"yielding", world.plasticReport.yielding}}}};
  j["porePressureSolver"] = {{"iterations", world.porePressureIterations},
                             {"lastStep",
                              {{"iterations", world.porePressureReport.iterations},
                               {"residual", world.porePressureReport.residual},
                               {"unknowns", world.porePressureReport.unknowns}}}};
  // interphaseDrag "bedShear": the sand over Shields' threshold in the last step.
  j["bedShear"] = {{"entrained", world.interphaseDrag == InterphaseDragLaw::bedShear ? world.drag.entrained : 0}};
  // Which limit chose each step (summed since the start), the last step's
  // limits in seconds (null where none applies) and its Darcy substeps.
  nlohmann::ordered_json boundBy = nlohmann::ordered_json::object(), limits = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < world.stepsBoundBy.size(); ++k) {
    boundBy[kStepLimitNames[k]] = world.stepsBoundBy[k];
    const Real value = world.lastLimits.value[k];
    limits[kStepLimitNames[k]] = std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
  }
  j["timeStep"] = {{"stepsBoundBy", boundBy},
                   {"lastStep", {{"binding", world.steps > 0 ? nlohmann::ordered_json(kStepLimitNames[int(world.lastLimits.binding)])
                                                              : nlohmann::ordered_json()},
                                 {"limits", limits},
                                 {"porousSubsteps", world.lastPorousSubsteps}}}};
  j["removed"] = removed;
  std::uint64_t rigidCount = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) rigidCount += ps.rigid[i];
  j["rigidParticles"] = rigidCount;
  j["clusters"] = world.clusterCount;
  // Water: free (fluid particles of the pore fluid's material) and stored in sand.
  double stored = 0, sandSaturation = 0;
  std::uint64_t sandCount = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (world.materials[ps.material[i]].isSand) {
      stored += ps.storedWater[i];
      sandSaturation += ps.saturation[i];
      ++sandCount;
    }
  const double freeWater = world.params.waterMaterial >= 0 ? mass[world.params.waterMaterial] : 0.0;
  j["water"] = {{"free", freeWater}, {"stored", stored}, {"total", freeWater + stored},
                {"absorbedParticles", world.ledger.absorbedCount},
                {"emittedParticles", world.ledger.sandEmittedCount}, {"toppedUpParticles", world.ledger.sandMergedCount},
                {"emittedMass", world.ledger.sandEmittedMass}, {"drained", world.ledger.drainedWater}};
  j["meanSandSaturation"] = sandCount ? sandSaturation / double(sandCount) : 0.0;
  return j;
}

}  // namespace silt

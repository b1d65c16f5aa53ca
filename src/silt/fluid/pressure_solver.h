#pragma once
// The pressure solver seam: how a step turns positions and velocities into a
// density and a pressure force. A method is a module behind this interface,
// chosen by the scene (simulation.pressureSolver): "wcsph" (fluid/wcsph.h)
// or "dfsph" (fluid/dfsph.h). The step calls, in this order:
//   computeDensity    after the neighbour search: particles.density (DFSPH
//                     also makes the velocity field divergence-free here);
//   addPressureAccelerations
//                     after the non-pressure accelerations: adds the
//                     pressure's part to particles.acceleration (WCSPH, an
//                     explicit force) or its velocity change to
//                     particles.velocity (DFSPH, implicit), writes
//                     particles.pressure (read by the sand stages) and the
//                     wall pressure (read by the wall friction).
// The step then integrates v += dt a. The solver owns its scratch; what must
// survive a checkpoint lives in particle columns.
#include <memory>
#include <string>
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/particle_store.h"

namespace silt {

// What a pressure solver reads and writes in one step.
struct FluidSystem {
  ParticleStore& particles;
  const NeighbourLists& neighbours;          // fluid-fluid pairs, self included
  BoundaryParticles& boundary;               // its pressure column is written
  const NeighbourLists& boundaryNeighbours;  // per particle: wall samples in reach
  const NeighbourLists& boundaryToFluid;     // per wall sample: particles in reach
  const CubicSplineKernel& kernel;
  const std::vector<MaterialParams>& materials;
  Vec3 gravity;
};

// Per step, for stats.jsonl.
struct PressureSolveReport {
  int divergenceIterations = 0;
  int densityIterations = 0;
  double densityError = 0;     // mean predicted compression at the density solve's end
  double divergenceError = 0;  // mean dt max(0, Drho/Dt) / rho_0 at the divergence solve's end
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual const char* name() const = 0;
  // The largest step the solver allows at this maximum speed.
  virtual Real timeStepLimit(Real smoothingLength, Real cfl, Real maxSpeed) const = 0;
  // The speed that scales the explicit terms built on c at this step: the
  // wall penalty (boundary/wall_repulsion.h), the artificial viscosity and the
  // wall friction (fluid/non_pressure_forces.h). c for WCSPH, whose step the
  // acoustic CFL already bounds.
  virtual Real penaltySpeed(Real dt, Real spacing) const = 0;
  // Once, on the bodies as the scene made them: the state at rest the
  // solver starts from (fluid/hydrostatic_start.h).
  virtual void prepareStart(ParticleStore& particles, const std::vector<Vec3>& walls, const Vec3& gravity, Real spacing,
                            const std::vector<MaterialParams>& materials) = 0;
  virtual void computeDensity(FluidSystem& system, Real dt, PressureSolveReport& report) = 0;
  virtual void addPressureAccelerations(FluidSystem& system, Real dt, PressureSolveReport& report) = 0;

  // A solver whose pressure is the solution of a density constraint (DFSPH)
  // can go on correcting it after addPressureAccelerations, iteration by
  // iteration, while another solve changes the velocities: the joint solve
  // of the sand's stress and the pressure (sim/stages.cpp). WCSPH's pressure
  // is explicit: false, and the two calls below are not made.
  virtual bool correctsDensity() const { return false; }
  // One iteration on the constraint of the step's density solve, its residual
  // evaluated at the velocities `current`, its velocity change added to both
  // `base` and `current`; particles.pressure follows. Returns whether the
  // residual it started from was under the density tolerance.
  virtual bool densityCorrectionIteration(FluidSystem&, Real /*dt*/, std::vector<Vec3>& /*current*/,
                                          std::vector<Vec3>& /*base*/, PressureSolveReport&) {
    return true;
  }
  // After the last iteration: the warm-start column and the wall pressure.
  virtual void finishDensityCorrection(FluidSystem&) {}
};

struct PressureSolverSettings {
  std::string method = "wcsph";  // "wcsph" or "dfsph"
  Real speedOfSound = 10;        // WCSPH: c of the acoustic CFL
  Real densityTolerance = Real(5e-4);     // DFSPH: mean compression at which the density solve stops
  Real divergenceTolerance = Real(1e-3);  // DFSPH: mean dt Drho/Dt / rho_0 at which the divergence solve stops
  int maxIterations = 100;                // DFSPH: cap per solve
  std::string acceleration = "none";      // DFSPH: "none" (relaxed Jacobi) or "chebyshev"
};

// Throws std::invalid_argument for an unknown method (the scene parser
// refuses those first, with the file and the key).
std::unique_ptr<PressureSolver> makePressureSolver(const PressureSolverSettings& settings);

// m / m_particle, at most 1: below 1 only for water that sand has partly
// absorbed. A pair with such a particle acts as that fraction of a pair
// (docs/model.md, "Light water particles").
inline Real massFraction(const MaterialParams& material, Real mass) {
  return mass < material.particleMass ? mass / material.particleMass : Real(1);
}

}  // namespace silt

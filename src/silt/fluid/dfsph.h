#pragma once
// Divergence-free SPH (Bender & Koschier 2015, 2017; "BK17"): an implicit
// pressure that keeps every particle at its rest density, so that the step is
// bound by the velocity CFL, dt <= cfl h / v_max, not by a speed of sound.
//
// Multiphase, in the number-density form of the WCSPH solver: particle i has
// its own mass m_i and rest density rho_0,i (sand: grains plus stored water),
// rho_i = m_i (sum_j W_ij + sum_b w_b W_ib), w_b = rho_0,i V_b / m_i (a wall
// sample as a particle of that number weight, Akinci 2012 eq. 5). With
// q_i = p_i / delta_i^2 (delta = rho / m) the pressure force is
//   F_i = -sum_j f_ij (q_i + q_j) grad W_ij - f_i sum_b w_b (q_i + q_b) grad W_ib,
// the form of BK17 eq. 9 with the WCSPH solver's wall term: q_b = p_b /
// delta_0,i^2, and p_b is Adami's extrapolation (Adami et al. 2012 eq. 27) of
// the solver's pressure plus its gravity term. (A wall that mirrors q_i, or
// one that takes q_i alone, drove a tank at rest into circulation: see
// CHANGELOG.md.) A change of q_i alone changes Drho_i/Dt by -dt q_i D_i, with
// (BK17 eq. 8 in this form, the share of q_i in p_b left to the iterations)
//   D_i = G'_i . G_i + sum_j (m_i / m_j) f_ij |grad W_ij|^2,
//   G_i = sum_j grad W_ij + sum_b w_b grad W_ib,
//   G'_i = sum_j f_ij grad W_ij + f_i sum_b w_b grad W_ib.
// Both solves are relaxed, projected Jacobi iterations (BK17 alg. 2 and 3,
// in the form of the reference implementation, SPlisHSPlasH): with s_i the
// compression predicted at the current velocities and s_i^0 the one before
// any pressure, each sets q_i <- max(0, q_i + r_i / (2 dt^2 D_i)) for the
// residual r_i = s_i + max(0, -s_i^0), then applies the change's velocity,
// until the mean max(0, r_i) / rho_0,i is under the tolerance:
//   divergence-free solve, on the velocities at the step's start, bulk
//     particles only: s_i = dt Drho_i/Dt; tolerance
//     simulation.divergenceTolerance;
//   constant-density solve, on the velocities after the non-pressure forces:
//     s_i = rho_i + dt Drho_i/Dt - rho_0,i; tolerance
//     simulation.densityTolerance.
// The pressure that acts in the step (particles.pressure: the sand stages,
// the wall friction, the frames) is the sum of both solves' pressures.
// Each starts from half its last pressure (warm start, BK17 sec. 4.4), kept in
// particle columns that a checkpoint saves. f_ij: see massFraction. Every mean
// is summed in a fixed order, so the iteration counts do not depend on the
// thread count.
#include <algorithm>
#include <vector>

#include "silt/fluid/hydrostatic_start.h"
#include "silt/fluid/pressure_solver.h"

namespace silt {

// grad W per neighbour-list slot at this step's positions: computed with D_i,
// then read by every iteration of both solves (the positions do not move
// within a step), the same values the iterations would compute.
struct PairGradients {
  std::vector<Vec3> fluid;  // grad W_ij per fluid slot, zero for the particle itself
  std::vector<Vec3> wall;   // grad W_ib per wall slot
  std::vector<Real> fraction;  // f_i per particle (massFraction), for the pair weights min(f_i, f_j)
  std::vector<Real> restDensity;  // rho_0,i per particle
  std::vector<char> uniform;      // 1 where f_j >= f_i for every neighbour j, so f_ij = f_i
};

class DfsphSolver final : public PressureSolver {
 public:
  explicit DfsphSolver(const PressureSolverSettings& settings) : settings_(settings) {}
  const char* name() const override { return "dfsph"; }
  Real timeStepLimit(Real smoothingLength, Real cfl, Real maxSpeed) const override;
  // The bodies' weight as the first warm start.
  void prepareStart(ParticleStore& particles, const std::vector<Vec3>& walls, const Vec3& gravity, Real spacing,
                    const std::vector<MaterialParams>&) override {
    setHydrostaticPressure(particles, walls, gravity, spacing);
    particles.densityPressure = particles.pressure;
  }
  // The penalty's stiffness 0.8 c^2 / dx^2 (boundary/wall_repulsion.h) stays
  // stable for symplectic Euler while c dt < 2.2 dx; c is capped at dx / dt.
  Real penaltySpeed(Real dt, Real spacing) const override {
    return dt > 0 ? std::min(settings_.speedOfSound, spacing / dt) : settings_.speedOfSound;
  }
  void computeDensity(FluidSystem& system, Real dt, PressureSolveReport& report) override;
  void addPressureAccelerations(FluidSystem& system, Real dt, PressureSolveReport& report) override;
  bool correctsDensity() const override { return true; }
  bool densityCorrectionIteration(FluidSystem& system, Real dt, std::vector<Vec3>& current,
                                  std::vector<Vec3>& base, PressureSolveReport& report) override;
  void finishDensityCorrection(FluidSystem& system) override;

 private:
  Real source(const FluidSystem& system, std::size_t i, Real dt, bool densitySolve,
              const std::vector<Vec3>& velocity) const;
  int solve(FluidSystem& system, Real dt, bool densitySolve, std::vector<Vec3>& velocity, double& error);

  PressureSolverSettings settings_;
  // Scratch, reused from step to step.
  std::vector<Real> inverseDiagonal_;  // 1 / D_i, 0 where D_i vanishes (a lone particle)
  std::vector<char> bulk_;             // enough neighbours for the divergence-free solve
  std::vector<Real> total_, divergenceTotal_, increment_;  // q summed over the iterations, and this one's
  std::vector<Real> previous_;  // q one iteration back (Chebyshev)
  std::vector<Real> clampOffset_;  // c_i: lifts an expanded particle's source to 0
  std::vector<double> partial_;
  std::vector<Real> wallPressure_;  // per wall sample, Pa
  std::vector<Real> wallWeights_;  // per boundary-to-fluid slot, q_f -> p_b (wallPressureWeights)
  std::vector<Vec3> predictedVelocity_;
  std::vector<Vec3> correctionVelocity_;  // densityCorrectionIteration's velocity change
  PairGradients gradients_;
};

}  // namespace silt

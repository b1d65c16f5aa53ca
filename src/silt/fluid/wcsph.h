#pragma once
// Weakly compressible SPH (Becker & Teschner 2007, "BT07"): the density by
// summation, the Tait equation of state, the wall pressure extrapolated from
// the fluid (Adami et al. 2012), and the symmetric pressure force. The step is
// bound by the acoustic CFL, dt <= cfl h / (c + v_max).
#include "silt/fluid/pressure_solver.h"

namespace silt {

// The symmetric pressure acceleration, added to particles.acceleration:
// -sum_j f_ij (p_i/delta_i^2 + p_j/delta_j^2) grad W_ij / m_i with the number
// density delta = rho / m (Solenthaler & Pajarola 2008), plus the wall
// samples as frozen particles of mass Psi_b = rho_0 V_b (Akinci 2012 eq. 10)
// at their extrapolated pressure. f_ij: see massFraction. The kernel
// gradients are the lists' (findNeighbours with the kernel).
void addWcsphPressureAccelerations(ParticleStore& particles, const NeighbourLists& neighbours,
                                   const BoundaryParticles& boundary, const NeighbourLists& boundaryNeighbours,
                                   const std::vector<MaterialParams>& materials);

class WcsphSolver final : public PressureSolver {
 public:
  explicit WcsphSolver(Real speedOfSound) : speedOfSound_(speedOfSound) {}
  const char* name() const override { return "wcsph"; }
  Real timeStepLimit(Real smoothingLength, Real cfl, Real maxSpeed) const override;
  Real penaltySpeed(Real, Real) const override { return speedOfSound_; }
  // The bodies' weight as frame 0's pressure.
  void prepareStart(ParticleStore& particles, const std::vector<Vec3>& walls, const Vec3& gravity, Real spacing,
                    const std::vector<MaterialParams>& materials) override;
  void computeDensity(FluidSystem& system, Real dt, PressureSolveReport& report) override;
  void addPressureAccelerations(FluidSystem& system, Real dt, PressureSolveReport& report) override;

 private:
  Real speedOfSound_;
};

}  // namespace silt

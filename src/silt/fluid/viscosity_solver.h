#pragma once
// The viscosity seam: how a step applies the Laplacian viscosity
//   a_i = 2(d + 2) sum_j nu_ij (m_j / rho_j) (v_ij . x_ij) / (r^2 + 0.01 h^2) grad W_ij
// (Monaghan 2005 eq. 6.5, nu_ij the pair mean of the particles' kinematic
// viscosities, mud included). Chosen by simulation.viscositySolver:
//   "explicit"  the term is part of the non-pressure pass
//               (fluid/non_pressure_forces.h) and bounds the step by
//               0.125 h^2 / nu_max (BT07 sec. 5): mud at 5 Pa s and
//               dx = 2.2 mm asks for 0.19 ms;
//   "implicit"  backward Euler, solved for the new velocities by conjugate
//               gradients after the other non-pressure forces (Weiler et al.
//               2018, sec. 4, with this operator), so it bounds nothing.
// The step calls apply() after the non-pressure accelerations and before
// the pressure solver, which then sees the viscous velocity.
#include <memory>
#include <string>
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

struct ViscositySolveReport {
  int iterations = 0;
  double residual = 0;  // |r| / |r_0| at the end (0: nothing to solve)
};

class ViscositySolver {
 public:
  virtual ~ViscositySolver() = default;
  virtual const char* name() const = 0;
  // Whether the non-pressure pass adds the viscous term itself.
  virtual bool explicitTerm() const = 0;
  // The largest step this solver allows with this largest kinematic viscosity.
  virtual Real timeStepLimit(Real smoothingLength, Real maxKinematicViscosity) const = 0;
  // particles.acceleration holds the other non-pressure accelerations; on
  // return it holds them plus the viscous one.
  virtual void apply(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
                     const std::vector<MaterialParams>& materials, Real smoothingLength, Real dt,
                     ViscositySolveReport& report) = 0;
};

struct ViscositySolverSettings {
  std::string method = "explicit";  // "explicit" or "implicit"
  Real tolerance = Real(1e-3);      // implicit: |r| / |r_0| at which conjugate gradients stop
  int maxIterations = 100;          // implicit: cap per step
};

// Throws std::invalid_argument for an unknown method (the scene parser
// refuses those first, with the file and the key).
std::unique_ptr<ViscositySolver> makeViscositySolver(const ViscositySolverSettings& settings);

// 2(d + 2), d = 3 (Monaghan 2005 eq. 6.5).
inline constexpr Real kViscosityFactor = 2 * (3 + 2);

}  // namespace silt

#pragma once
// Implicit Laplacian viscosity (simulation.viscositySolver = "implicit"):
// backward Euler for the operator of fluid/viscosity_solver.h, solved for
// the new velocities by block-Jacobi preconditioned conjugate gradients
// (Weiler, Koschier, Brand & Bender 2018, sec. 4). Multiplied by m_i, with
// the pair volume m_j / rho_ij, rho_ij = (rho_i + rho_j) / 2,
//   m_i v_i - dt K sum_j nu_ij (m_i m_j / rho_ij) (v_ij . x_ij) / (r^2 + eps) grad W_ij = m_i v*_i,
// the system is symmetric positive definite (grad W_ij x_ij^T = W'(r)/r x x^T,
// W' <= 0) and its pair terms are antisymmetric: momentum is conserved to
// the solver's tolerance. v* is v + dt a (the other non-pressure forces).
// With equal densities the operator is the explicit one; at a water-mud
// interface it takes the pair's mean density instead of the neighbour's.
#include "silt/core/conjugate_gradient.h"
#include "silt/fluid/viscosity_solver.h"

namespace silt {

class ImplicitViscositySolver final : public ViscositySolver {
 public:
  explicit ImplicitViscositySolver(const ViscositySolverSettings& settings) : settings_(settings) {}
  const char* name() const override { return "implicit"; }
  bool explicitTerm() const override { return false; }
  Real timeStepLimit(Real, Real) const override;
  void apply(ParticleStore& particles, const NeighbourLists& neighbours, const CubicSplineKernel& kernel,
             const std::vector<MaterialParams>& materials, Real smoothingLength, Real dt,
             ViscositySolveReport& report) override;

 private:
  // (A u)_i for the pair terms held in pairScale_.
  void multiply(const ParticleStore& particles, const NeighbourLists& neighbours, const std::vector<Vec3>& u,
                std::vector<Vec3>& out) const;

  ViscositySolverSettings settings_;
  // Per neighbour slot, dt K nu_ij m_i m_j / rho_ij / (r^2 + eps) (dW/dr)/r: the
  // pair's term is this times x_ij (grad W_ij = (dW/dr)/r x_ij), which the
  // product forms from the positions it reads anyway; 4 bytes a slot, not 12.
  std::vector<Real> pairScale_;
  std::vector<Mat3> inverseDiagonal_;  // per particle: the inverse of A's 3x3 diagonal block
  std::vector<Vec3> solution_, product_;
  ConjugateGradientScratch<Vec3> solver_;
};

}  // namespace silt

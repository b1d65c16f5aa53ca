#pragma once
// Sand as a rigid-plastic Drucker-Prager continuum with stress memory
// (`"granularModel": "druckerPrager"`, docs/model.md "Sand that fails by
// stress").
//
// Each sand particle carries a deviatoric stress s (tension positive, Pa),
// kept from step to step and rotated with the material (Jaumann). Each step
// finds the s that keeps the sand from deforming, within the yield surface
//
//   sqrt(J2(s)) <= sin(phi) p' + cos(phi) c                          (1)
//
// (Drucker-Prager matched to Mohr-Coulomb in plane strain for a plastic flow
// without dilatancy, docs/model.md), by projected Jacobi iterations (with
// "granularAcceleration": "nesterov", accelerated as Nesterov's method,
// Mazhar et al. 2015), on
//
//   v = v* + (dt/rho_i) sum_j V_j (s_i L_i + s_j L_j) grad W_ij       (2)
//   s_i <- proj_(1) (s_i + omega rho_i / (dt kappa_i) dev D_i(v))      (3)
//
// where D_i is the strain rate from the kernel-gradient-corrected velocity
// gradient (Bonet & Lok 1999) and kappa_i = V_i tr(sum_j V_j gradW gradW^T)/3 is
// the Jacobi diagonal of D_i in s_i. Where (1) binds, the sand flows with
// the stress on the yield surface, along its strain rate (associated in the
// deviatoric plane, as ZB05's frictional stress); inside it, the sand is
// static and carries whatever stress holds it. Neither the yield test nor
// the converged stress contains dt, unlike LD09's sigma_r = rho dx^2 D / dt.
//
// The mean stress p is the pressure solver's less the pore water's (Terzaghi's
// effective pressure; p_w = 0 unless "simulation.effectiveStress" is
// "terzaghi"), Shepard-interpolated over the sand around i (the pressure of
// one particle is noisy); p' = max(p, 0).
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

struct PlasticStressSettings {
  int maxIterations = 50;       // simulation.granularIterations
  Real tolerance = Real(0.01);  // simulation.granularTolerance: the mean sqrt(J2(D)) left in static sand, 1/s
  // omega in (3). The diagonal estimate leaves out the neighbours' own
  // updates, which the Jacobi sweep makes at the same time; measured on a
  // standing column, 0.5 and 0.3 oscillate without converging, 0.15 converges
  // (docs/model.md). It is a ratio, the same at any dx and dt.
  Real relaxation = Real(0.15);
  // simulation.granularAcceleration: Nesterov's momentum on the iterations
  // ("nesterov"), or plain projected Jacobi ("none").
  bool accelerate = false;
};

struct PlasticStressReport {
  int iterations = 0;
  Real residual = 0;        // the last iteration's mean |dev D| of static sand, 1/s
  std::size_t yielding = 0;  // sand particles on the yield surface after the solve
};

// The sand pairs of one step, gathered once by beginPlasticStress and read by
// every iteration: positions and densities do not change within the solve,
// so neither do the kernel, its gradient or the volumes. For sand particle
// i, slots offset[i] .. offset[i+1] hold its sand neighbours j in the
// neighbour lists' order, i itself included with a zero gradient (so that
// every sum runs over the same terms in the same order as over the lists).
struct SandPairCache {
  std::vector<std::uint32_t> offset;  // n + 1; a particle that is not sand has no slot
  std::vector<std::uint32_t> index;   // j
  std::vector<Vec3> gradient;         // grad_i W_ij, 0 for j = i
  std::vector<Real> kernel;           // W_ij
  std::vector<Real> volume;           // per particle: V_j = m_j / rho_j
};

struct PlasticStressScratch {
  SandPairCache pairs;
  std::vector<Mat3> gradientCorrection;  // L_i = (sum_j V_j (x_j - x_i) grad W_ij^T)^-1, or I
  std::vector<Real> jacobiScale;          // omega rho_i / (dt kappa_i), 0 where i has no sand neighbour
  std::vector<Real> yieldStress;          // right side of (1), Pa
  std::vector<Mat3> extrapolated;        // y_i, Nesterov's point (.cpp)
  std::vector<Mat3> stressTerm;           // y_i L_i, the stress the velocities (2) are evaluated at
  std::vector<Mat3> previousStress;      // s_i of the iteration before
  std::vector<Vec3> velocity;             // (2)
  std::vector<std::uint8_t> atYield;
  std::vector<Real> residual;  // sqrt(J2(D)) of static sand, 0 elsewhere
  std::vector<double> partialSums;  // orderedSum's per-block partials, kept so that a step does not allocate
  int momentumAge = 0;               // Nesterov's k since the last restart
  Real lastResidual = 0;             // the iteration before's residual, for the restart
};

// sqrt(J2) of a symmetric stress: sqrt(s:s / 2), s its deviator.
Real rootJ2(const Mat3& stress);

// The largest sqrt(J2) sand with friction angle atan(tanPhi) and Mohr-Coulomb
// cohesion c holds under mean stress p (compression positive), (1).
Real druckerPragerYield(Real tanPhi, Real cohesion, Real pressure);

// Scales the deviator s onto the surface sqrt(J2) = yield when it lies
// outside; returns whether it did.
bool projectOntoYieldSurface(Mat3& deviator, Real yield);

// One step of the solve above on the predicted velocities v* (particles.velocity,
// sand rows only), updating particles.granularStress, particles.velocity and
// particles.rigid (1 = inside the yield surface, static). Each particle's
// friction coefficient and cohesion are the saturation laws' (LD09 eq. 6, in
// the sqrt(3) sigma_s form of MaterialParams). It is begin, the iterations
// until converged or settings.maxIterations, then finish.
void solvePlasticStress(ParticleStore& particles, const NeighbourLists& neighbours,
                        const std::vector<MaterialParams>& materials, const PlasticStressSettings& settings, Real dt,
                        PlasticStressScratch& scratch, PlasticStressReport& report);

// The solve in its parts, for a caller that interleaves its iterations with
// another solve's (sim/stages.cpp: the joint solve with DFSPH's density
// constraint). begin: the correction, the Jacobi diagonal, the yield stress
// and the stress carried over, and the step's sand pairs (scratch.pairs),
// which the other parts read. One iteration is two calls:
// plasticStressVelocities, the velocities (2) of the current stress on top of
// particles.velocity (which the caller may change between iterations) into
// scratch.velocity, every row; then plasticStressUpdate, (3) on
// scratch.velocity as it then is (the caller may change it in between too),
// with updateYield the yield stress following particles.pressure as it is now;
// it returns whether the residual is under the tolerance. finish: the
// velocities of the final stress into particles.velocity, and the static flags.
void beginPlasticStress(ParticleStore& particles, const NeighbourLists& neighbours,
                        const std::vector<MaterialParams>& materials, const PlasticStressSettings& settings, Real dt,
                        PlasticStressScratch& scratch, PlasticStressReport& report);
void plasticStressVelocities(const ParticleStore& particles, const std::vector<MaterialParams>& materials, Real dt,
                             PlasticStressScratch& scratch);
bool plasticStressUpdate(ParticleStore& particles, const std::vector<MaterialParams>& materials,
                         const PlasticStressSettings& settings, bool updateYield, PlasticStressScratch& scratch,
                         PlasticStressReport& report);
void finishPlasticStress(ParticleStore& particles, const std::vector<MaterialParams>& materials, Real dt,
                         PlasticStressScratch& scratch, PlasticStressReport& report);

}  // namespace silt

#pragma once
// The pressure of the water in the pores of saturated sand, for the effective
// stress (`"simulation.effectiveStress": "terzaghi"`, docs/model.md
// "Effective stress").
//
// Terzaghi (1943): the skeleton of a saturated soil carries only the
// effective stress, the total stress less the pore-water pressure p_w, so
// friction and yield read p' = p - p_w. In silt, free water and sand fill
// separate space and the water in the pores is a stored mass, so p_w has no
// particles of its own: it is solved for on the saturated sand.
//
// Over the time of a step the pore water is quasi-static and incompressible
// in a rigid skeleton. Darcy's law q = -(K/mu_w) grad(p_w - rho_w g . x) with
// div q = 0 then makes the hydraulic head a harmonic function over the
// saturated sand,
//
//   div(K grad(p_w - rho_w g . x)) = 0,                                     (1)
//
// with the head of the free water where the sand touches it (p_w = p_f,
// averaged over the water near the interface), the
// air's p_w = 0 where it touches unsaturated sand or nothing (a free surface),
// p_w = 0 at a draining face (a boundary's drainFaces, its samples known
// neighbours of (2)), and no flow through other walls. At rest this is the hydrostatic pressure below
// the water surface, whether the bed is submerged or holds its own water
// table, and with a head difference it is the steady seepage of a
// permeameter. (1) is discretised with the Brookshaw (1985) / Cleary &
// Monaghan (1999) Laplacian, per pair of particles at x_ij, r = |x_ij|,
//
//   sum_j w_ij (p_i - p_j) = sum_j w_ij rho_w g . x_ij,
//   w_ij = K_ij V (-2 x_ij . grad W_ij) / (r^2 + 0.01 h^2),                  (2)
//
// K_ij the harmonic mean of the two permeabilities (the sand's own towards
// free water). The matrix is symmetric positive definite once one particle
// of each saturated region touches water or air, and is solved by
// Jacobi-preconditioned conjugate gradients, warm-started from the last
// step's p_w, with ordered sums (the same bits for any thread count).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "silt/boundary/boundary_particles.h"
#include "silt/core/conjugate_gradient.h"
#include "silt/core/kernel.h"
#include "silt/core/material.h"
#include "silt/core/neighbour_grid.h"
#include "silt/core/particle_store.h"

namespace silt {

// Sand at this saturation or above holds connected pore water that carries
// pressure; below it the pores hold air at p_w = 0 (the capillary pull of
// moist sand is its cohesion, porous/saturation_laws.h).
constexpr Real kSaturatedPores = Real(0.95);

// A saturated particle whose neighbourhood (sand, water and walls, self
// included) fills less than this share of its kernel lies at a free surface.
// On the lattice, with the support 2 dx: 1 inside a body and one layer below
// a surface, 0.85 on a flat surface, 0.72 on an edge, 0.61 at a corner; the
// margin below 1 is for packings a few percent loose.
constexpr Real kFreeSurfaceFill = Real(0.93);

struct PorePressureSettings {
  Real tolerance = Real(1e-3);  // simulation.porePressureTolerance: |r| under this share of |b|
  int maxIterations = 200;      // simulation.porePressureIterations
};

struct PorePressureParams {
  Real waterDensity;  // rho_w
  Vec3 gravity;
  Real bulkVolume;  // V = dx^3
  Real smoothingLength;
  Real spacing;  // dx
};

struct PorePressureReport {
  int iterations = 0;
  double residual = 0;      // |r| / |b| at the end
  std::size_t unknowns = 0;  // saturated sand particles solved for
};

struct PorePressureScratch {
  std::vector<char> unknown;       // 1: saturated sand inside a body (solved for)
  std::vector<char> headFromWater;  // 1: saturated surface sand under free water (known: the water's head)
  std::vector<Real> waterPressure;  // free water touching sand: its Shepard-averaged head, as a pressure at x_i
  std::vector<Real> pairWeight;    // w_ij of (2) per neighbour-list slot, 0 unless i is unknown
  std::vector<double> diagonal;    // sum_j w_ij
  std::vector<double> rightSide;   // the gravity source and the known neighbours' p
  std::vector<double> solution, product;
  std::vector<double> partial;     // ordered-sum blocks
  ConjugateGradientScratch<double> solver;
};

// Solves (2) and writes particles.porePressure: 0 for water and unsaturated
// sand; at a saturated free surface the weight of the half spacing of water
// above the particle's centre, rho_w (-g . n) dx / 2; never negative.
void solvePorePressure(ParticleStore& particles, const NeighbourLists& neighbours, const BoundaryParticles& boundary,
                       const NeighbourLists& boundaryNeighbours, const CubicSplineKernel& kernel,
                       const std::vector<MaterialParams>& materials, const PorePressureParams& params,
                       const PorePressureSettings& settings, PorePressureScratch& scratch,
                       PorePressureReport& report);

}  // namespace silt

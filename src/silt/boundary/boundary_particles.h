#pragma once
// Static boundary samples (Akinci et al. 2012) with their volumes and a
// neighbour grid of their own.
#include <vector>

#include "silt/core/kernel.h"
#include "silt/core/neighbour_grid.h"

namespace silt {

struct BoundaryParticles {
  std::vector<Vec3> position;
  std::vector<Real> volume;    // given (lattice walls) or 0, then V_b = 1 / sum_k W_bk (Akinci 2012 eq. 4)
  std::vector<Real> friction;  // sigma_b of the boundary each sample belongs to
  std::vector<Real> sandFriction;  // Coulomb coefficient against sand
  std::vector<Real> stickiness;    // peak stickiness pull on damp sand, m/s^2 (0: not sticky)
  std::vector<char> drain;         // 1: drains the sand's pore water at p_w = 0 (a boundary's drainFaces)
  bool anyDrain = false;           // some sample drains: the flows look for drains only then
  // Per sample, the point of its draining face: the face is at p = 0, and the
  // water in the filter behind it at that face's head, so the sample holds
  // p_b = rho_w g . (x_b - drainPoint_b).
  std::vector<Vec3> drainPoint;
  std::vector<Real> pressure;  // extrapolated from the fluid each step (Adami et al. 2012)
  UniformGrid grid;

  std::size_t size() const { return position.size(); }
  bool drains(std::size_t b) const { return b < drain.size() && drain[b]; }
  // A draining face holds the head of its face. Sample b takes the value that
  // a field linear along the face's normal has there, extrapolated from x
  // through the face (Morris et al. 1997's wall extrapolation): the pair's
  // difference from x to b is beta (value at x - value at the face), with
  // beta = 1 + min(3, d_b / d_x), d the distances from the face. Without it a
  // sample dx from the lowest particle, but only dx/2 behind the face, held
  // the face's value and read as a resistance.
  Real drainFactor(std::size_t b, const Vec3& x) const {
    const Vec3 inward = drainPoint[b] - position[b];
    const Real behind = inward.norm();
    if (!(behind > 0)) return 1;
    const Real above = (x - drainPoint[b]).dot(inward) / behind;
    return above > behind / 3 ? 1 + behind / above : Real(4);
  }
};

// Builds the grid and computes the volumes not given (0) from the boundary
// samples alone, Akinci 2012 eq. 4, the sample itself included.
void finalizeBoundary(BoundaryParticles& boundary, const CubicSplineKernel& kernel, const Vec3& origin,
                      const Vec3& extent);

// Wall pressure extrapolated from the fluid, Adami, Hu & Adams 2012 eq. 27:
// p_b = (sum_f p_f W_bf + g . sum_f rho_f (x_b - x_f) W_bf) / sum_f W_bf,
// clamped at 0; zero where no fluid is near. Makes a resting column's wall
// pressure hydrostatic instead of squeezing the first fluid layer.
void extrapolateBoundaryPressure(BoundaryParticles& boundary, const std::vector<Vec3>& fluidPosition,
                                 const std::vector<Real>& fluidDensity, const std::vector<Real>& fluidPressure,
                                 const NeighbourLists& boundaryToFluid, const CubicSplineKernel& kernel,
                                 const Vec3& gravity);

}  // namespace silt

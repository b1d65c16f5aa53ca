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
  std::vector<Real> pressure;  // extrapolated from the fluid each step (Adami et al. 2012)
  UniformGrid grid;

  std::size_t size() const { return position.size(); }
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

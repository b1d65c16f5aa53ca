#pragma once
// The SPH velocity gradient of the sand around a particle, shared by both
// granular models (LD09's strain rate in friction.cpp, the Drucker-Prager
// solve in plastic_stress.cpp):
//
//   grad u_i = sum_j V_j (u_j - u_i) (x) grad_i W_ij,   V_j = m_j / rho_j
//
// (the difference form, Monaghan 1992), over the sand neighbours j only (water and walls do not shear the grains'
// skeleton). It is the plain gradient; a caller that corrects it multiplies
// by L_i on the right (Bonet & Lok 1999).
#include <cstddef>
#include <cstdint>

#include "silt/core/neighbour_grid.h"

namespace silt {

// One pair's term, V_j (u_j - u_i) (x) grad_i W_ij, added to the gradient.
inline void addVelocityGradientTerm(Mat3& gradient, Real volume, const Vec3& velocityDifference, const Vec3& gradW) {
  gradient += volume * velocityDifference * gradW.transpose();
}

// visit(j, xij, w, volume, gradW) is called for every sand neighbour j, i itself
// included (with gradW = 0), w = W_ij, so that a caller gathers its other
// neighbour sums (pressure, moment matrix) in the same pass. A template, so
// that the visit inlines: no indirect call inside the per-particle loop. The
// kernel is the lists' (findNeighbours with the kernel).
template <class IsSand, class Visit>
inline Mat3 sandVelocityGradient(std::size_t i, const Vec3* velocity, const Vec3* position, const Real* mass,
                                 const Real* density, const NeighbourLists& neighbours, const IsSand& isSand,
                                 Visit&& visit) {
  Mat3 gradient = Mat3::Zero();
  const Vec3& ui = velocity[i];
  for (std::uint32_t k = neighbours.begin(i); k < neighbours.end(i); ++k) {
    const std::uint32_t j = neighbours.index[k];
    if (!isSand(j)) continue;
    const Vec3 xij = position[i] - position[j];
    const Real volume = mass[j] / density[j];
    if (j == i) {
      visit(j, xij, neighbours.kernelValue[k], volume, Vec3::Zero().eval());
      continue;
    }
    const Vec3 gradW = neighbours.kernelDerivative[k] * xij;
    visit(j, xij, neighbours.kernelValue[k], volume, gradW);
    addVelocityGradientTerm(gradient, volume, velocity[j] - ui, gradW);
  }
  return gradient;
}

template <class IsSand>
inline Mat3 sandVelocityGradient(std::size_t i, const Vec3* velocity, const Vec3* position, const Real* mass,
                                 const Real* density, const NeighbourLists& neighbours, const IsSand& isSand) {
  return sandVelocityGradient(i, velocity, position, mass, density, neighbours, isSand,
                              [](std::uint32_t, const Vec3&, Real, Real, const Vec3&) {});
}

}  // namespace silt

#include "silt/fluid/dfsph.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "silt/core/ordered_sum.h"

namespace silt {
namespace {

// A particle with fewer neighbours (wall samples included, itself not) is at
// a free surface, where a sum-based density rate is biased low and the
// divergence-free solve would glue it to the bulk (the threshold of the
// DFSPH reference implementation, SPlisHSPlasH, in 3D).
constexpr std::uint32_t kMinBulkNeighbours = 20;

// Adds to velocity the change that the pressure q and the wall pressure p_b
// (Pa, per wall sample) make in one step:
// dv_i = -dt / m_i [sum_j f_ij (q_i + q_j) grad W_ij + f_i sum_b w_b (q_i + p_b / delta_0,i^2) grad W_ib],
// delta_0 = rho_0 / m: the WCSPH solver's wall term (Akinci 2012 eq. 10 with Adami's p_b).
// With zeroPressure (q = 0 everywhere: the wall's gravity term alone) the
// fluid pairs add nothing and only particles beside a wall are visited.
void addPressureVelocity(const FluidSystem& s, const PairGradients& g, const std::vector<Real>& q,
                         const std::vector<Real>& wallPressure, Real dt, std::vector<Vec3>& velocity,
                         bool zeroPressure = false) {
  const ParticleStore& ps = s.particles;
  const std::size_t n = ps.size();
  const Real* m = ps.mass.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (zeroPressure && s.boundaryNeighbours.begin(i) == s.boundaryNeighbours.end(i)) continue;
    const Real fi = g.fraction[i];
    const Real qi = zeroPressure ? Real(0) : q[i];
    Vec3 force = Vec3::Zero();
    // The particle's own slot has a zero gradient, so it adds nothing.
    if (!zeroPressure && g.uniform[i]) {  // every f_ij is f_i: one product per particle, not per pair
      const std::uint32_t* j = s.neighbours.index.data();
      force = -fourWaySum(s.neighbours.begin(i), s.neighbours.end(i), Vec3::Zero().eval(),
                          [&](std::uint32_t k) { return ((qi + q[j[k]]) * g.fluid[k]).eval(); });
      force *= fi;
    } else if (!zeroPressure) {
      const std::uint32_t* j = s.neighbours.index.data();
      force = -fourWaySum(s.neighbours.begin(i), s.neighbours.end(i), Vec3::Zero().eval(), [&](std::uint32_t k) {
        return (std::min(fi, g.fraction[j[k]]) * (qi + q[j[k]]) * g.fluid[k]).eval();
      });
    }
    const Real rho0 = g.restDensity[i];
    const Real wallScale = (m[i] / rho0) * (m[i] / rho0);  // p_b -> q_b
    Vec3 wall = Vec3::Zero();
    for (std::uint32_t k = s.boundaryNeighbours.begin(i); k < s.boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = s.boundaryNeighbours.index[k];
      const Real qSum = qi + wallPressure[b] * wallScale;
      if (qSum == 0) continue;
      wall += qSum * s.boundary.volume[b] * g.wall[k];
    }
    force -= fi * (rho0 / m[i]) * wall;  // w_b = rho_0,i V_b / m_i
    velocity[i] += (dt / m[i]) * force;
  }
}

// For each wall sample, the kernel-weighted average over its fluid neighbours,
// sum_f weighted(f, x_b - x_f, W_bf) / sum_f W_bf, where weighted gives the
// value times W_bf; 0 where no fluid is near (the form of Adami 2012 eq. 27).
template <typename Value>
void averageOverWallNeighbours(const FluidSystem& s, Value&& weighted, std::vector<Real>& average) {
  const std::size_t nb = s.boundary.size();
  average.resize(nb);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b) {
    Real weight = 0, sum = 0;
    for (std::uint32_t k = s.boundaryToFluid.begin(b); k < s.boundaryToFluid.end(b); ++k) {
      const std::uint32_t f = s.boundaryToFluid.index[k];
      const Vec3 xbf = s.boundary.position[b] - s.particles.position[f];
      const Real w = s.kernel.value(xbf.norm());
      weight += w;
      sum += weighted(f, xbf, w);
    }
    average[b] = weight > 0 ? sum / weight : Real(0);
  }
}

// The weights of the wall pressure that the fluid pressure q gives, Adami
// 2012 eq. 27 without its gravity term (which wallHydrostaticPressure holds):
// p_b = sum_f p_f W_bf / sum_f W_bf with p_f = q_f delta_f^2, so per
// boundary-to-fluid slot W_bf delta_f^2 / sum_f W_bf. Set once per step (the
// positions and densities do not change within it), read by every iteration.
void wallPressureWeights(const FluidSystem& s, std::vector<Real>& weights) {
  const ParticleStore& ps = s.particles;
  const std::size_t nb = s.boundary.size();
  weights.resize(s.boundaryToFluid.index.size());
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b) {
    Real weight = 0;
    for (std::uint32_t k = s.boundaryToFluid.begin(b); k < s.boundaryToFluid.end(b); ++k) {
      const std::uint32_t f = s.boundaryToFluid.index[k];
      const Real w = s.kernel.value((s.boundary.position[b] - ps.position[f]).norm());
      const Real delta = ps.density[f] / ps.mass[f];
      weights[k] = w * delta * delta;
      weight += w;
    }
    const Real inverse = weight > 0 ? Real(1) / weight : Real(0);
    for (std::uint32_t k = s.boundaryToFluid.begin(b); k < s.boundaryToFluid.end(b); ++k) weights[k] *= inverse;
  }
}

// p_b from q with those weights. Linear in q, so that an iteration's
// increment of q gives the increment of p_b.
void extrapolateWallPressure(const FluidSystem& s, const std::vector<Real>& weights, const std::vector<Real>& q,
                             std::vector<Real>& wallPressure) {
  const std::size_t nb = s.boundary.size();
  wallPressure.resize(nb);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b) {
    Real sum = 0;
    for (std::uint32_t k = s.boundaryToFluid.begin(b); k < s.boundaryToFluid.end(b); ++k)
      sum += weights[k] * q[s.boundaryToFluid.index[k]];
    wallPressure[b] = sum;
  }
}

// Adami's gravity term, g . sum_f rho_f (x_b - x_f) W_bf / sum_f W_bf, at
// least 0: the weight of the layer between a wall sample and the fluid it
// holds, which a wall pressure copied from the fluid lacks. Without it a
// particle along a side wall gets no vertical pressure gradient from the wall.
void wallHydrostaticPressure(const FluidSystem& s, std::vector<Real>& wallPressure) {
  const ParticleStore& ps = s.particles;
  averageOverWallNeighbours(
      s, [&](std::uint32_t f, const Vec3& xbf, Real w) { return w * ps.density[f] * s.gravity.dot(xbf); },
      wallPressure);
  for (Real& p : wallPressure) p = std::max(Real(0), p);
}

// Drho_i/Dt = m_i sum_j (v_i - v_j) . grad W_ij + rho_0,i sum_b V_b v_i . grad W_ib (static walls).
inline Real densityRate(const FluidSystem& s, const PairGradients& g, std::size_t i, const std::vector<Vec3>& v) {
  const ParticleStore& ps = s.particles;
  const Vec3 vi = v[i];
  const std::uint32_t* j = s.neighbours.index.data();
  // The own slot's gradient is zero.
  const Real fluid = fourWaySum(s.neighbours.begin(i), s.neighbours.end(i), Real(0),
                                [&](std::uint32_t k) { return (vi - v[j[k]]).dot(g.fluid[k]); });
  Real wall = 0;
  for (std::uint32_t k = s.boundaryNeighbours.begin(i); k < s.boundaryNeighbours.end(i); ++k) {
    const std::uint32_t b = s.boundaryNeighbours.index[k];
    wall += s.boundary.volume[b] * vi.dot(g.wall[k]);
  }
  return ps.mass[i] * fluid + g.restDensity[i] * wall;
}

}  // namespace

Real DfsphSolver::timeStepLimit(Real smoothingLength, Real cfl, Real maxSpeed) const {
  return maxSpeed > 0 ? cfl * smoothingLength / maxSpeed : std::numeric_limits<Real>::infinity();  // BK17 sec. 4.4
}

void DfsphSolver::computeDensity(FluidSystem& s, Real dt, PressureSolveReport& report) {
  ParticleStore& ps = s.particles;

  // rho_i (the sums of fluid/density.h, term by term in the same order, so
  // the same bits), D_i (BK17 eq. 8 in this form) and the bulk flags, at this
  // step's positions: one pass over the pairs, with the lists' kernel and its gradient.
  const std::size_t n = ps.size();
  inverseDiagonal_.resize(n);
  bulk_.resize(n);
  gradients_.fluid.resize(s.neighbours.index.size());
  gradients_.wall.resize(s.boundaryNeighbours.index.size());
  gradients_.fraction.resize(n);
  gradients_.restDensity.resize(n);
  gradients_.uniform.resize(n);
  const Vec3* x = ps.position.data();
  const Real* m = ps.mass.data();
  const MaterialIndex* mat = ps.material.data();
  s.neighbours.requireKernels("DfsphSolver::computeDensity", n);
  s.boundaryNeighbours.requireKernels("DfsphSolver::computeDensity", n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    gradients_.fraction[i] = massFraction(s.materials[mat[i]], m[i]);
    gradients_.restDensity[i] = particleRestDensity(s.materials[mat[i]], m[i]);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Real fi = gradients_.fraction[i];
    Vec3 fluidSum = Vec3::Zero(), fluidSumWeighted = Vec3::Zero();
    Real squares = 0;
    Real numberDensity = 0;  // sum_j W_ij, self included
    bool uniform = true;     // f_j >= f_i for every neighbour: f_ij = f_i
    for (std::uint32_t k = s.neighbours.begin(i); k < s.neighbours.end(i); ++k) {
      const std::uint32_t j = s.neighbours.index[k];
      numberDensity += s.neighbours.kernelValue[k];
      if (j == i) {
        gradients_.fluid[k] = Vec3::Zero();
        continue;
      }
      const Vec3 gradW = s.neighbours.kernelDerivative[k] * (x[i] - x[j]);
      gradients_.fluid[k] = gradW;
      uniform = uniform && gradients_.fraction[j] >= fi;
      const Real fij = std::min(fi, gradients_.fraction[j]);
      fluidSum += gradW;
      fluidSumWeighted += fij * gradW;
      squares += (m[i] / m[j]) * fij * gradW.squaredNorm();
    }
    Vec3 wall = Vec3::Zero();
    Real boundaryVolume = 0;  // sum_b V_b W_ib
    for (std::uint32_t k = s.boundaryNeighbours.begin(i); k < s.boundaryNeighbours.end(i); ++k) {
      const std::uint32_t b = s.boundaryNeighbours.index[k];
      boundaryVolume += s.boundary.volume[b] * s.boundaryNeighbours.kernelValue[k];
      gradients_.wall[k] = s.boundaryNeighbours.kernelDerivative[k] * (x[i] - s.boundary.position[b]);
      wall += s.boundary.volume[b] * gradients_.wall[k];
    }
    ps.density[i] = m[i] * numberDensity + gradients_.restDensity[i] * boundaryVolume;
    gradients_.uniform[i] = uniform;
    wall *= gradients_.restDensity[i] / m[i];
    // The wall pressure's share of q_i (through p_b) is left to the iterations.
    const Real diagonal = (fluidSumWeighted + fi * wall).dot(fluidSum + wall) + squares;
    inverseDiagonal_[i] = diagonal > 0 ? Real(1) / diagonal : Real(0);
    const std::uint32_t count =
        (s.neighbours.end(i) - s.neighbours.begin(i) - 1) + (s.boundaryNeighbours.end(i) - s.boundaryNeighbours.begin(i));
    bulk_[i] = count >= kMinBulkNeighbours;
  }

  wallPressureWeights(s, wallWeights_);

  if (dt <= 0) return;
  // The divergence-free solve on the velocities as they are (BK17 alg. 2),
  // on the bulk particles only.
  report.divergenceIterations = solve(s, dt, false, ps.velocity, report.divergenceError);
}

void DfsphSolver::addPressureAccelerations(FluidSystem& s, Real dt, PressureSolveReport& report) {
  ParticleStore& ps = s.particles;
  const std::size_t n = ps.size();
  predictedVelocity_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) predictedVelocity_[i] = ps.velocity[i] + dt * ps.acceleration[i];
  // The wall's gravity term is independent of q: applied once.
  wallHydrostaticPressure(s, wallPressure_);
  addPressureVelocity(s, gradients_, total_, wallPressure_, dt, predictedVelocity_, /*zeroPressure=*/true);
  report.densityIterations = solve(s, dt, true, predictedVelocity_, report.densityError);

  // The pressure found, p = q delta^2, the next warm start; the pressure that
  // acted in this step, for the sand stages, the wall friction and the frames,
  // is the sum of both solves' (each is a pressure applied over dt: at rest the
  // divergence-free solve carries most of the weight).
  // The pressure's velocity change goes into v itself, as the divergence-free
  // solve's does, and particles.acceleration keeps the explicit (non-pressure)
  // accelerations, so that v += dt a still gives the corrected v*. The step's
  // acceleration limit 0.25 sqrt(h/|a|) (Monaghan 1992) is a bound for
  // explicit forces: the implicit pressure's |dv|/dt at an impact grows as the
  // step shrinks, and the velocity CFL bounds its effect (Bender & Koschier
  // 2017 bound their steps by the CFL condition alone).
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Real delta = ps.density[i] / ps.mass[i];
    ps.densityPressure[i] = total_[i] * delta * delta;
    ps.pressure[i] = ps.densityPressure[i] + ps.divergencePressure[i];
    ps.velocity[i] = predictedVelocity_[i] - dt * ps.acceleration[i];
  }
  extrapolateBoundaryPressure(s.boundary, ps.position, ps.density, ps.pressure, s.boundaryToFluid, s.kernel,
                              s.gravity);
}

// The constant-density solve's relaxed, projected Jacobi iteration (solve
// below), continued on velocities that another solve has changed since: the
// residual r_i = s_i(current) + c_i keeps the clamp offsets c_i of the step's
// solve (an expanded particle is still asked for no change from its state
// before any pressure, so expansion that the other solve makes counts as
// residual that lowers q_i), and the pressure's velocity change goes into
// both base and current.
bool DfsphSolver::densityCorrectionIteration(FluidSystem& s, Real dt, std::vector<Vec3>& current,
                                             std::vector<Vec3>& base, PressureSolveReport& report) {
  ParticleStore& ps = s.particles;
  const std::size_t n = ps.size();
  if (n == 0 || total_.size() != n) return true;
  const Real invDt2 = Real(1) / (dt * dt);
  constexpr Real kRelaxation = 0.5;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) increment_[i] = source(s, i, dt, true, current) + clampOffset_[i];
  // The residual of the projected system: |r_i| where q_i > 0 (an expansion
  // that the other solve made under a pressure counts), max(0, r_i) where q_i = 0.
  report.densityError = orderedSum(n, partial_, [&](std::size_t i) {
                          const Real r = total_[i] > 0 ? std::abs(increment_[i]) : std::max(Real(0), increment_[i]);
                          return r / gradients_.restDensity[i];
                        }) /
                        double(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Real updated = std::max(Real(0), total_[i] + kRelaxation * increment_[i] * invDt2 * inverseDiagonal_[i]);
    increment_[i] = updated - total_[i];
    total_[i] = updated;
    const Real delta = ps.density[i] / ps.mass[i];
    ps.pressure[i] = total_[i] * delta * delta + ps.divergencePressure[i];
  }
  extrapolateWallPressure(s, wallWeights_, increment_, wallPressure_);
  // The wall pressure that the wall friction reads follows (Adami's p_b is
  // linear in the fluid's pressure up to its clamp at 0, which the sum keeps;
  // finishDensityCorrection extrapolates it anew).
  const std::size_t nb = s.boundary.size();
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b)
    s.boundary.pressure[b] = std::max(Real(0), s.boundary.pressure[b] + wallPressure_[b]);
  correctionVelocity_.assign(n, Vec3::Zero());
  addPressureVelocity(s, gradients_, increment_, wallPressure_, dt, correctionVelocity_);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    base[i] += correctionVelocity_[i];
    current[i] += correctionVelocity_[i];
  }
  report.densityIterations += 1;
  return report.densityError <= settings_.densityTolerance;
}

void DfsphSolver::finishDensityCorrection(FluidSystem& s) {
  ParticleStore& ps = s.particles;
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Real delta = ps.density[i] / ps.mass[i];
    ps.densityPressure[i] = total_[i] * delta * delta;
    ps.pressure[i] = ps.densityPressure[i] + ps.divergencePressure[i];
  }
  extrapolateBoundaryPressure(s.boundary, ps.position, ps.density, ps.pressure, s.boundaryToFluid, s.kernel,
                              s.gravity);
}

// The compression of particle i predicted at the current velocities, kg/m^3
// per step, before the clamp (positive: compressed):
// density solve: rho*_i - rho_0,i with rho*_i = rho_i + dt Drho_i/Dt;
// divergence solve: dt Drho_i/Dt on bulk particles, 0 elsewhere.
Real DfsphSolver::source(const FluidSystem& s, std::size_t i, Real dt, bool densitySolve,
                         const std::vector<Vec3>& velocity) const {
  const ParticleStore& ps = s.particles;
  if (inverseDiagonal_[i] == 0) return 0;
  if (densitySolve) {
    const Real rho0 = gradients_.restDensity[i];
    return ps.density[i] + dt * densityRate(s, gradients_, i, velocity) - rho0;
  }
  return bulk_[i] ? dt * densityRate(s, gradients_, i, velocity) : Real(0);
}

// Relaxed, projected Jacobi iterations on q (BK17 alg. 2 and 3, in the form
// of the reference implementation, SPlisHSPlasH): the system asks that the
// pressure remove the compression predicted from the velocities before any
// pressure, clamped at 0 (an expanded particle is asked for no change), so the
// residual is r_i = s_i(v) + c_i with c_i = max(0, -s_i(v_0)); then
// q_i <- max(0, q_i + omega r_i / (dt^2 D_i)). omega = 1/2 keeps the mode that
// alternates from particle to particle from growing (its eigenvalue of
// D^-1 A is near 2), and the projection lets a pressure that overshot come
// down again, where adding only left it as noise. Until the mean max(0, r_i)
// over rho_0 is under the tolerance. With "pressureAcceleration": "chebyshev"
// the Jacobi updates are Chebyshev-accelerated, and the stopping mean counts
// |r_i| where q_i > 0.
int DfsphSolver::solve(FluidSystem& s, Real dt, bool densitySolve, std::vector<Vec3>& velocity, double& error) {
  ParticleStore& ps = s.particles;
  const std::size_t n = ps.size();
  std::vector<Real>& total = densitySolve ? total_ : divergenceTotal_;
  total.resize(n);
  increment_.resize(n);
  clampOffset_.resize(n);
  error = 0;
  if (n == 0) return 0;
  const Real invDt2 = Real(1) / (dt * dt);
  constexpr Real kRelaxation = 0.5;

  // Warm start (BK17 sec. 4.4): half the last solve's pressure, where the
  // particle is compressed again. Halving lets a pressure that is no longer
  // needed fade (the reference implementation's choice). Each solve keeps its
  // pressure in its own particle column, which a checkpoint saves.
  const std::vector<Real>& last = densitySolve ? ps.densityPressure : ps.divergencePressure;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Real s0 = source(s, i, dt, densitySolve, velocity);
    clampOffset_[i] = std::max(Real(0), -s0);
    const Real delta = ps.density[i] / ps.mass[i];
    total[i] = s0 > 0 ? Real(0.5) * std::max(Real(0), last[i]) / (delta * delta) : Real(0);
  }
  extrapolateWallPressure(s, wallWeights_, total, wallPressure_);
  addPressureVelocity(s, gradients_, total, wallPressure_, dt, velocity);

  const double tolerance = densitySolve ? settings_.densityTolerance : settings_.divergenceTolerance;
  const int minIterations = densitySolve ? 2 : 1;
  int iterations = 0;
  // Chebyshev semi-iteration (Golub & Varga 1961, in the form of Wang 2015 eq. 12):
  // q_k+1 = omega_k+1 (q^_k+1 - q_k-1) + q_k-1, q^ the relaxed Jacobi update,
  // omega_1 = 1, omega_2 = 2 / (2 - rho^2), omega_k+1 = 4 / (4 - rho^2 omega_k),
  // rho the spectral radius assumed for the Jacobi iteration. The first
  // iterations are plain, as Wang advises.
  const bool chebyshev = settings_.acceleration == "chebyshev";
  constexpr Real kChebyshevRadius = 0.95;
  constexpr int kChebyshevDelay = 2;
  Real omega = 1;
  if (chebyshev) previous_.assign(total.begin(), total.end());
  for (;;) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) increment_[i] = source(s, i, dt, densitySolve, velocity) + clampOffset_[i];
    // The mean compression left, max(0, r_i). Chebyshev's updates overshoot,
    // so with them the residual of the projected system counts: |r_i| where
    // q_i > 0 (an overshot pressure's expansion counts), max(0, r_i) where
    // q_i = 0. (The plain iterations rise from below; with that residual the
    // tank at rest with XSPH went from a gradient within 3.1 % to 3.6 %.)
    error = orderedSum(n, partial_, [&](std::size_t i) {
              const Real r = chebyshev && total[i] > 0 ? std::abs(increment_[i]) : std::max(Real(0), increment_[i]);
              return r / gradients_.restDensity[i];
            }) /
            double(n);
    if ((iterations >= minIterations && error <= tolerance) || iterations >= settings_.maxIterations) break;
    if (chebyshev) {
      const Real rho2 = kChebyshevRadius * kChebyshevRadius;
      omega = iterations < kChebyshevDelay    ? Real(1)
              : iterations == kChebyshevDelay ? Real(2) / (Real(2) - rho2)
                                              : Real(4) / (Real(4) - rho2 * omega);
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const Real jacobi = std::max(Real(0), total[i] + kRelaxation * increment_[i] * invDt2 * inverseDiagonal_[i]);
        const Real updated = std::max(Real(0), omega * (jacobi - previous_[i]) + previous_[i]);
        previous_[i] = total[i];
        increment_[i] = updated - total[i];
        total[i] = updated;
      }
    } else {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const Real updated = std::max(Real(0), total[i] + kRelaxation * increment_[i] * invDt2 * inverseDiagonal_[i]);
        increment_[i] = updated - total[i];
        total[i] = updated;
      }
    }
    extrapolateWallPressure(s, wallWeights_, increment_, wallPressure_);
    addPressureVelocity(s, gradients_, increment_, wallPressure_, dt, velocity);
    ++iterations;
  }

  if (!densitySolve) {
    // Kept as a pressure (q delta^2, Pa s / dt) for the next warm start.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Real delta = ps.density[i] / ps.mass[i];
      ps.divergencePressure[i] = total[i] * delta * delta;
    }
  }
  return iterations;
}

}  // namespace silt

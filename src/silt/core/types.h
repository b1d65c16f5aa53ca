#pragma once
// Scalar and vector types used throughout silt.
// Real is float by default: measured faster than double with the same
// validation results at the resolutions silt targets (docs/performance.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace silt {

#ifdef SILT_USE_DOUBLE
using Real = double;
#else
using Real = float;
#endif

using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Vec3d = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;

using ParticleId = std::uint64_t;
using MaterialIndex = std::uint32_t;

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace silt

#pragma once
/// Fixed-size linear-algebra types and physical constants used across SWAN.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swan {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kGravity = 9.81;  ///< [m/s²]

}  // namespace swan

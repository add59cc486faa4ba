#include "ros_frames.hpp"

#include <cmath>
#include <stdexcept>

#include "swan/common/rotation.hpp"

namespace swan::rosbridge {

Mat3 EnuFromSwan() { return Rx(kPi / 2); }

Vec3 EnuFromWorld(const Vec3& v_0) { return {v_0.x(), -v_0.z(), v_0.y()}; }

Vec3 WorldFromEnu(const Vec3& v_enu) { return {v_enu.x(), v_enu.z(), -v_enu.y()}; }

Vec3 FluFromBody(const Vec3& v_b) { return {v_b.x(), -v_b.z(), v_b.y()}; }

Quat EnuAttitude(const Quat& q_0b) {
  // R_enu_flu = C R_0b Cᵀ, with C the quarter turn about x: as quaternions q_C q_0b q_C⁻¹.
  const Quat q_c(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()));
  Quat q = q_c * q_0b.normalized() * q_c.conjugate();
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of the two signs, w ≥ 0
  return q;
}

Quat EnuAttitudeFromEuler(double heading, double pitch, double roll) {
  return EnuAttitude(Quat(RotationFromEuler({heading, pitch, roll})));
}

double HeadingFromEnuAttitude(const Quat& q_enu_flu) {
  const Vec3 forward = q_enu_flu.normalized() * Vec3::UnitX();
  const double horizontal = std::hypot(forward.x(), forward.y());
  if (!(horizontal > 1e-9)) {
    throw std::invalid_argument("the forward axis of the attitude is vertical or not finite: no heading");
  }
  return std::atan2(forward.y(), forward.x());  // ENU (x, y) = (X0, −Z0) = SWAN's (ξ, ζ)
}

}  // namespace swan::rosbridge

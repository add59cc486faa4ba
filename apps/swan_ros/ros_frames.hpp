#pragma once
/// SWAN's frames as the ROS node swan_ros presents them (docs/ros.md "Frames"). This header knows
/// nothing of ROS: it maps SWAN's Y-up world and body frames to the REP 103 / REP 105 ones (ENU
/// world, FLU base_link), so the maps are tested without a ROS installation. It needs only Eigen
/// and compiles as C++17, the language of Debian's ROS 1 message headers.
///
///   world:  ENU (x east, y north, z up) = (X0, −Z0, Y0)            math.md §1.1
///   body:   base_link (x forward, y left, z up) = (x_b, −z_b, y_b)  math.md §1.2
///
/// Both maps are the same proper rotation C = Rx(+90°), so an attitude R_0b (body → world) becomes
/// R_enu_flu = C · R_0b · Cᵀ. With SWAN's R_0b = Ry(φ) Rz(ψ) Rx(ϑ) (math.md §1.3) this is
/// Rz(φ) Ry(−ψ) Rx(ϑ): ROS yaw = heading φ, ROS pitch = −ψ (ROS pitch is nose down), ROS roll = ϑ.
#include "swan/common/types.hpp"

namespace swan::rosbridge {

/// C = Rx(+90°): ENU coordinates of a SWAN world vector, FLU coordinates of a SWAN body vector.
Mat3 EnuFromSwan();

/// A world point or vector of {0} in ENU: (X0, −Z0, Y0).
Vec3 EnuFromWorld(const Vec3& v_0);
/// The inverse: an ENU point or vector in {0}: (x, z, −y).
Vec3 WorldFromEnu(const Vec3& v_enu);
/// A body vector of {b} (x_b forward, y_b up, z_b starboard) in base_link FLU: (x_b, −z_b, y_b).
Vec3 FluFromBody(const Vec3& v_b);

/// The attitude of base_link in ENU from SWAN's q_0b (body → world).
Quat EnuAttitude(const Quat& q_0b);
/// The same from SWAN's heading φ, pitch ψ and roll ϑ [rad] (a navigation estimate).
Quat EnuAttitudeFromEuler(double heading, double pitch, double roll);

/// The SWAN heading φ [rad] of a base_link attitude given in ENU: the bearing of the forward
/// axis, counter-clockwise from east (X0) seen from above, in (−π, π]. For a level attitude it
/// is the ROS yaw. Throws std::invalid_argument when the forward axis is vertical (no heading).
double HeadingFromEnuAttitude(const Quat& q_enu_flu);

}  // namespace swan::rosbridge

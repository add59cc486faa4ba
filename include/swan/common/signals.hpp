#pragma once
/// The signals that cross the controller/plant boundary. The plant produces SensorData; a
/// controller sees only SensorData and answers with an ActuatorCommand. Neither side includes the
/// other: this header is the whole contract.
#include "swan/common/types.hpp"

namespace swan {

/// What the vehicle's sensors report (ideal or with noise/bias added by the simulator).
struct SensorData {
  double t{0.0};                       ///< time [s]
  Vec3 theta{Vec3::Zero()};            ///< encoder joint angles θ_i, absolute multi-turn [rad]
  Vec3 theta_rate{Vec3::Zero()};       ///< joint rates from the encoders [rad/s]
  Vec3 motor_current{Vec3::Zero()};    ///< armature currents [A]
  double prop_speed{0.0};              ///< propeller speed n [rev/s]
  Vec3 p_0G{Vec3::Zero()};             ///< position of G in world {0} [m] (navigation solution)
  Vec3 v_b{Vec3::Zero()};              ///< velocity of G over ground, body axes (u, v, w) [m/s]
  double heading{0.0};                 ///< φ [rad]
  double pitch{0.0};                   ///< ψ [rad]
  double roll{0.0};                    ///< ϑ [rad]
  Vec3 w_b{Vec3::Zero()};              ///< body rates (p, q, r) [rad/s]
};

/// What a controller commands.
struct ActuatorCommand {
  Vec3 motor_voltage{Vec3::Zero()};    ///< amplifier output demand per wrist motor [V]
  double prop_speed{0.0};              ///< propeller speed set-point n* [rev/s]
};

}  // namespace swan

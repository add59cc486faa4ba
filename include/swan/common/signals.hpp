#pragma once
/// The signals that cross the controller/plant boundary. The plant produces SensorData; a
/// controller sees only SensorData and answers with an ActuatorCommand. Neither side includes the
/// other: this header is the whole contract.
#include <array>
#include <cstdint>

#include "swan/common/types.hpp"

namespace swan {

/// The vehicle's navigation solution: what every controller consumes for position, velocity and
/// attitude. The navigation filter (swan::nav, docs/navigation.md) makes it from sensor samples;
/// with the `ideal` sensor profile the simulator fills it with the true state.
struct NavigationState {
  Vec3 p_0G{Vec3::Zero()};            ///< position of G in world {0} [m]
  Vec3 v_b{Vec3::Zero()};             ///< velocity of G over ground, body axes (u, v, w) [m/s]
  double heading{0.0};                ///< φ [rad]
  double pitch{0.0};                  ///< ψ [rad]
  double roll{0.0};                   ///< ϑ [rad]
  Vec3 w_b{Vec3::Zero()};             ///< body rates (p, q, r), gyro bias removed [rad/s]
  Vec3 v_water_b{Vec3::Zero()};       ///< velocity of G through the water, body axes [m/s]
  Vec3 current_0{Vec3::Zero()};       ///< water current, world axes [m/s]
  Vec3 sigma_p{Vec3::Zero()};         ///< 1-sigma of each world coordinate of p_0G [m]
  Vec3 sigma_v{Vec3::Zero()};         ///< 1-sigma of each component of v_b [m/s]
  Vec3 sigma_attitude{Vec3::Zero()};  ///< 1-sigma of (heading, pitch, roll) [rad]
  Vec3 sigma_current{Vec3::Zero()};   ///< 1-sigma of each world component of current_0 [m/s]
  std::uint32_t health{0};            ///< NavHealth bits; 0 = every aid fresh and consistent
};

/// Bits of NavigationState::health.
enum NavHealth : std::uint32_t {
  kNavDvlStale = 1u << 0,        ///< no DVL sample accepted for longer than the filter's stale time
  kNavFixStale = 1u << 1,        ///< no position fix accepted for longer than the stale time
  kNavDepthStale = 1u << 2,      ///< no depth sample for longer than the stale time
  kNavAhrsStale = 1u << 3,       ///< no AHRS sample for longer than the stale time
  kNavFixRejected = 1u << 4,     ///< the last position fix failed the innovation gate
  kNavDvlRejected = 1u << 5,     ///< the last DVL sample failed the innovation gate
  kNavNotInitialised = 1u << 6,  ///< the filter has not had the samples it starts from
};

/// What the vehicle's sensors report to the controllers: the drives' own sensors (encoders,
/// currents, propeller speed), sampled at the servo rate, and the navigation solution.
struct SensorData : NavigationState {
  double t{0.0};                     ///< time [s]
  Vec3 theta{Vec3::Zero()};          ///< encoder joint angles θ_i, absolute multi-turn [rad]
  Vec3 theta_rate{Vec3::Zero()};     ///< joint rates from the encoders [rad/s]
  Vec3 motor_current{Vec3::Zero()};  ///< armature currents [A]
  double prop_speed{0.0};            ///< propeller speed n [rev/s]
};

/// Raw navigation-sensor samples, as the sensor suite (swan::sim) delivers them to the filter.
/// Each `fresh` flag says the sample arrived since the previous delivery; `t` is the time the
/// measurement describes (for a position fix, earlier than the time it arrives).
struct AhrsSample {
  bool fresh{false};
  double t{0.0};            ///< [s]
  double heading{0.0};      ///< magnetic heading φ [rad]
  double pitch{0.0};        ///< ψ [rad]
  double roll{0.0};         ///< ϑ [rad]
  Vec3 gyro{Vec3::Zero()};  ///< body rates (p, q, r) with gyro bias and noise [rad/s]
};
struct DvlSample {
  bool fresh{false};
  double t{0.0};
  Vec3 v_b{Vec3::Zero()};  ///< velocity over ground (bottom track), body axes [m/s]
};
struct DepthSample {
  bool fresh{false};
  double t{0.0};
  double depth{0.0};  ///< depth below the surface datum, −Y0 [m]
};
struct FixSample {
  bool fresh{false};
  double t{0.0};            ///< the time the fix describes (arrival − latency) [s]
  Vec3 p_0G{Vec3::Zero()};  ///< acoustic (USBL/LBL) position of G, world {0} [m]
};
/// One delivery of the sensor suite: everything that arrived since the previous one.
struct NavSamples {
  double t{0.0};  ///< delivery time [s]
  AhrsSample ahrs;
  DvlSample dvl;
  DepthSample depth;
  FixSample fix;
};

/// What the navigation filter is told of the vehicle's own actuation: the thrust force the
/// controller commands, in body axes, from which it predicts the velocity through the water.
struct NavInput {
  Vec3 thrust_force_b{Vec3::Zero()};  ///< [N]
};

/// What a controller commands.
struct ActuatorCommand {
  Vec3 motor_voltage{Vec3::Zero()};  ///< amplifier output demand per wrist motor [V]
  double prop_speed{0.0};            ///< propeller speed set-point n* [rev/s]
  /// Power to each drive's amplifier. A drive whose power is cut gets 0 V whatever its amplifier
  /// would output (its winding shorted: back-EMF braking); what the vehicle does to a drive it
  /// has found faulty (docs/faults.md).
  std::array<bool, 3> drive_enabled{{true, true, true}};
};

}  // namespace swan

#pragma once
/// The controller interface the simulator drives. A controller sees SensorData only (it never
/// includes swan::plant) and is ticked at two rates: the vehicle loops (guidance, attitude, speed,
/// torque balance) and the servo loops (allocation, motor PIDs).
#include "swan/common/signals.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// Mission outcome reported by a controller.
/// kDegradedUnreachable: a drive failed and the degraded mode cannot reach the target;
/// kDegradedFailed: the mission failed while flying in the degraded mode (docs/faults.md).
/// failure_reason() says why.
enum class MissionState { kRunning, kComplete, kFailed, kDegradedUnreachable, kDegradedFailed };

/// Internal references a controller exposes for telemetry (NaN-free; 0 when unused).
struct ControlTelemetry {
  double heading_ref{0.0};              ///< φ* [rad]
  double pitch_ref{0.0};                ///< ψ* [rad]
  double speed_ref{0.0};                ///< v* [m/s]
  double thrust_ref{0.0};               ///< T* [N]
  double delta_d_ref{0.0};              ///< δd* after limits [rad]
  double delta_r_ref{0.0};              ///< δr* after limits [rad]
  Vec3 thrust_axis_ref{Vec3::UnitX()};  ///< t(δd*, δr*): the thrust axis asked for, roll-free frame (math.md §3.4, D2)
  double duct_angle_ref{0.0};           ///< σ* [rad]
  double duct_rate_ref{0.0};            ///< σ̇* [rad/s]
  Vec3 theta_ref{Vec3::Zero()};         ///< θ_i* [rad]
  double cross_track{0.0};              ///< guidance cross-track error [m] (signed)
  int leg{0};                           ///< index of the mission leg/segment being flown
  bool holding{false};                  ///< docking: arrived, keeping station at P0
  int dock_hold_prediction{-1};       ///< docking, preset heading: 1 φ0 holdable, 0 not, −1 not made (math.md §6.8)
  double dock_cross_current{0.0};     ///< the estimated current across φ0 when it was made [m/s]
  double dock_cross_limit{0.0};       ///< the largest cross current the preset hold carries [m/s]
  bool dock_heading_released{false};  ///< into_current applied: φ0 given up, the heading is free
  int fault_drive{0};                 ///< drive found faulty, 1..3 (0 = none)
  int fault_class{0};                 ///< DriveFaultClass of that drive (0 none, 1 stuck, 2 runaway, 3 weak)
  double fault_time{0.0};             ///< when it was found [s] (0 while none)
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Called once with the first sensor sample, before any tick.
  virtual void Start(const SensorData& s) = 0;
  /// Outer loops, at the vehicle rate.
  virtual void TickVehicle(const SensorData& s) = 0;
  /// Inner loops, at the servo rate; writes the actuator command.
  virtual void TickServo(const SensorData& s, ActuatorCommand& out) = 0;
  virtual const ControlTelemetry& telemetry() const = 0;
  virtual MissionState mission_state() const { return MissionState::kRunning; }
  /// One sentence on why the mission failed ("" when not known).
  virtual const char* failure_reason() const { return ""; }
  /// One sentence on a change the controller made to the mission it was given, for example a
  /// final heading given up to the current ("" when none).
  virtual const char* mission_note() const { return ""; }
};

}  // namespace swan

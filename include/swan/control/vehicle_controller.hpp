#pragma once
/// The complete vehicle controller (docs/code.md §1): the autopilot (guidance, attitude and
/// speed loops) at the vehicle rate feeding the thrust-vector control (torque balance at the
/// vehicle rate; allocation and servo loops at the servo rate). This is what runs on the vehicle.
#include "swan/control/autopilot.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/drive_monitor.hpp"
#include "swan/control/thrust_vector_control.hpp"

namespace swan {

class VehicleController final : public Controller {
 public:
  VehicleController(const WristModel& wrist, const TvcParams& tvc, const AttitudeParams& attitude,
                    const SpeedParams& speed, const GuidanceParams& guidance, const MissionParams& mission,
                    const VehicleModelParams& vehicle, const DriveMonitorParams& fault_detection = {});

  void Start(const SensorData& s) override;
  void TickVehicle(const SensorData& s) override;
  void TickServo(const SensorData& s, ActuatorCommand& out) override;
  const ControlTelemetry& telemetry() const override { return telemetry_; }
  MissionState mission_state() const override {
    if (unreachable_[0] != '\0') return MissionState::kDegradedUnreachable;
    if (degraded_failure_[0] != '\0') return MissionState::kDegradedFailed;
    return autopilot_.mission_state();
  }
  const char* failure_reason() const override {
    if (unreachable_[0] != '\0') return unreachable_;
    if (degraded_failure_[0] != '\0') return degraded_failure_;
    return autopilot_.failure_reason();
  }
  const char* mission_note() const override { return autopilot_.dock_supervisor().note(); }

  const Autopilot& autopilot() const { return autopilot_; }
  const ThrustVectorControl& tvc() const { return tvc_; }
  const AutopilotOutput& last_output() const { return last_; }
  const DriveMonitor& drive_monitor() const { return monitor_; }
  /// Degraded mode (a drive held): the propeller-speed limit of the roll bound [rev/s], the top
  /// speed it allows [m/s] (math.md §5.1.2), and the reachable set computed when the drive was held.
  double degraded_prop_speed_max() const { return n_degraded_; }
  double degraded_speed_max() const { return u_degraded_; }
  const HeldReachableSet& degraded_reachable_set() const { return reach_; }

 private:
  /// Degraded mode: the propeller speed the roll bound and its rate limit allow for n_ref.
  double DegradedPropSpeed(double n_ref, double t, double dt);

  Autopilot autopilot_;
  ThrustVectorControl tvc_;
  DriveMonitor monitor_;
  AutopilotOutput last_{};
  Vec3 last_voltage_{Vec3::Zero()};  // the voltages commanded at the last servo tick
  ControlTelemetry telemetry_{};
  double t_vehicle_{0.0};
  double t_servo_{0.0};
  double n_degraded_;          // |n*| limit once a drive is held [rev/s]
  double u_degraded_;          // top speed at the thrust of that limit [m/s]
  double min_speed_;           // degraded_min_speed [m/s]
  double ramp_;                // degraded_thrust_ramp [s]
  double t_hold_{0.0};         // when the drive was held [s]
  bool reversal_{false};       // degraded mode: a propeller reversal under way
  double reversal_sign_{0.0};  // … towards this sign of q
  double q_degraded_{0.0};     // degraded mode: the propeller's n|n| commanded, rate-limited [rev²/s²]
  HeldReachableSet reach_{};
  double unreachable_since_{-1.0};  // first servo tick of the current run of unsolvable held-joint ticks
  char unreachable_[200]{};         // reason of kDegradedUnreachable, "" while reachable
  char degraded_failure_[512]{};    // reason of kDegradedFailed: the fault, the mode's limits, the mission's reason
};

}  // namespace swan

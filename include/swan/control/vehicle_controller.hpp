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
    return unreachable_[0] != '\0' ? MissionState::kDegradedUnreachable : autopilot_.mission_state();
  }
  const char* failure_reason() const override {
    return unreachable_[0] != '\0' ? unreachable_ : autopilot_.failure_reason();
  }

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
  Autopilot autopilot_;
  ThrustVectorControl tvc_;
  DriveMonitor monitor_;
  AutopilotOutput last_{};
  Vec3 last_voltage_{Vec3::Zero()};  // the voltages commanded at the last servo tick
  ControlTelemetry telemetry_{};
  double t_vehicle_{0.0};
  double t_servo_{0.0};
  double n_degraded_;   // |n*| limit once a drive is held [rev/s]
  double u_degraded_;   // top speed at the thrust of that limit [m/s]
  double min_speed_;    // degraded_min_speed [m/s]
  double ramp_;         // degraded_thrust_ramp [s]
  double t_hold_{0.0};  // when the drive was held [s]
  HeldReachableSet reach_{};
  double unreachable_since_{-1.0};  // first servo tick of the current run of unsolvable held-joint ticks
  char unreachable_[200]{};         // reason of kDegradedUnreachable, "" while reachable
};

}  // namespace swan

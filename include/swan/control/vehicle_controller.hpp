#pragma once
/// The complete vehicle controller (DESIGN.md data flow): the autopilot (guidance, attitude and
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
                    const SpeedParams& speed, const GuidanceParams& guidance,
                    const MissionParams& mission, const VehicleModelParams& vehicle,
                    const DriveMonitorParams& fault_detection = {});

  void Start(const SensorData& s) override;
  void TickVehicle(const SensorData& s) override;
  void TickServo(const SensorData& s, ActuatorCommand& out) override;
  const ControlTelemetry& telemetry() const override { return telemetry_; }
  MissionState mission_state() const override { return autopilot_.mission_state(); }
  const char* failure_reason() const override { return autopilot_.failure_reason(); }

  const Autopilot& autopilot() const { return autopilot_; }
  const ThrustVectorControl& tvc() const { return tvc_; }
  const AutopilotOutput& last_output() const { return last_; }
  const DriveMonitor& drive_monitor() const { return monitor_; }

 private:
  Autopilot autopilot_;
  ThrustVectorControl tvc_;
  DriveMonitor monitor_;
  AutopilotOutput last_{};
  Vec3 last_voltage_{Vec3::Zero()};  // the voltages commanded at the last servo tick
  ControlTelemetry telemetry_{};
  double t_vehicle_{0.0};
  double t_servo_{0.0};
};

}  // namespace swan

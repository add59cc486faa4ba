#include "swan/control/vehicle_controller.hpp"

namespace swan {

VehicleController::VehicleController(const WristModel& wrist, const TvcParams& tvc,
                                     const AttitudeParams& attitude, const SpeedParams& speed,
                                     const GuidanceParams& guidance, const MissionParams& mission,
                                     const VehicleModelParams& vehicle, const DriveMonitorParams& fault_detection)
    : autopilot_(attitude, speed, guidance, mission, vehicle),
      tvc_(wrist, tvc),
      monitor_(fault_detection, tvc.model, tvc.servo) {}

void VehicleController::Start(const SensorData& s) {
  autopilot_.Start(s);
  tvc_.Start(s);
  tvc_.ReleaseDuctRate();
  monitor_.Reset();
  last_voltage_.setZero();
  t_vehicle_ = t_servo_ = s.t;
  telemetry_ = ControlTelemetry{};
  tvc_.FillTelemetry(telemetry_);
}

void VehicleController::TickVehicle(const SensorData& s) {
  const double dt = s.t - t_vehicle_;
  t_vehicle_ = s.t;
  last_ = autopilot_.Update(s, dt);
  tvc_.SetDemand(last_.deflection_ref, last_.prop_speed_ref);
  tvc_.UpdateVehicle(s, dt);
  telemetry_.heading_ref = last_.heading_ref;
  telemetry_.pitch_ref = last_.pitch_ref;
  telemetry_.speed_ref = last_.speed_ref;
  telemetry_.thrust_ref = last_.thrust_ref;
  telemetry_.cross_track = last_.cross_track;
  telemetry_.leg = last_.leg;
  telemetry_.holding = last_.phase == AutopilotPhase::kHolding;
  tvc_.FillTelemetry(telemetry_);
}

void VehicleController::TickServo(const SensorData& s, ActuatorCommand& out) {
  const double dt = s.t - t_servo_;
  t_servo_ = s.t;
  if (!monitor_.faulted() && monitor_.Update(s, last_voltage_, dt).kind != DriveFaultClass::kNone) {
    // A drive failed: hold it (its power cut) and point the thrust with the two others.
    const DriveDiagnosis& d = monitor_.diagnosis();
    tvc_.HoldDrive(d.drive);
    telemetry_.fault_drive = d.drive + 1;
    telemetry_.fault_class = static_cast<int>(d.kind);
    telemetry_.fault_time = d.time;
  }
  tvc_.TickServo(s, dt, out);
  last_voltage_ = out.motor_voltage;
  tvc_.FillTelemetry(telemetry_);
}

}  // namespace swan

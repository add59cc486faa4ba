#include "swan/control/vehicle_controller.hpp"

namespace swan {

VehicleController::VehicleController(const WristModel& wrist, const TvcParams& tvc,
                                     const AttitudeParams& attitude, const SpeedParams& speed,
                                     const GuidanceParams& guidance, const MissionParams& mission,
                                     const VehicleModelParams& vehicle)
    : autopilot_(attitude, speed, guidance, mission, vehicle), tvc_(wrist, tvc) {}

void VehicleController::Start(const SensorData& s) {
  autopilot_.Start(s);
  tvc_.Start(s);
  tvc_.ReleaseDuctRate();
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
  tvc_.FillTelemetry(telemetry_);
}

void VehicleController::TickServo(const SensorData& s, ActuatorCommand& out) {
  const double dt = s.t - t_servo_;
  t_servo_ = s.t;
  tvc_.TickServo(s, dt, out);
  tvc_.FillTelemetry(telemetry_);
}

}  // namespace swan

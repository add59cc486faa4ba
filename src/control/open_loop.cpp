#include "swan/control/open_loop.hpp"

#include <cmath>

#include "swan/wrist/thrust.hpp"

namespace swan {

double CalcPropSpeedForThrust(const ControllerModelParams& m, double thrust) {
  return PropellerSpeedForThrust(PropellerEstimate(m), thrust);
}

double CalcThrustEstimate(const ControllerModelParams& m, double prop_speed) {
  return PropellerThrust(PropellerEstimate(m), prop_speed);
}

double ScheduledPropSpeed(const OpenLoopParams& p, const ControllerModelParams& m, double t) {
  const bool after = t >= p.t_step;
  if (p.prop_mode == PropScheduleMode::kThrust) {
    return CalcPropSpeedForThrust(m, after ? p.thrust1 : p.thrust0);
  }
  return after ? p.n1 : p.n0;
}

Deflection ScheduledDeflection(const OpenLoopParams& p, double t) {
  if (p.deflection_mode == DeflectionScheduleMode::kConstant) {
    return {p.delta_d, p.delta_r};
  }
  double x = p.offset_tilt * std::cos(p.offset_azimuth);
  double y = p.offset_tilt * std::sin(p.offset_azimuth);
  if (t >= p.sine_start) {
    const double s = p.sine_amplitude * std::sin(kTwoPi * p.sine_frequency * (t - p.sine_start));
    x += s * std::cos(p.sine_azimuth);
    y += s * std::sin(p.sine_azimuth);
  }
  return ToDeflection(TiltAzimuth{std::hypot(x, y), std::atan2(y, x)});
}

OpenLoopController::OpenLoopController(const WristModel& wrist, const TvcParams& tvc, const OpenLoopParams& p)
    : p_(p), tvc_(wrist, tvc) {}

void OpenLoopController::UpdateDemand(double t) {
  const double n = ScheduledPropSpeed(p_, tvc_.params().model, t);
  tvc_.SetDemand(ScheduledDeflection(p_, t), n);
  telemetry_.thrust_ref = p_.prop_mode == PropScheduleMode::kThrust ? (t >= p_.t_step ? p_.thrust1 : p_.thrust0)
                                                                    : CalcThrustEstimate(tvc_.params().model, n);
}

void OpenLoopController::Start(const SensorData& s) {
  tvc_.Start(s);
  if (p_.duct_mode == DuctScheduleMode::kFixedRate) {
    tvc_.OverrideDuctRate(p_.duct_rate);
  } else {
    tvc_.ReleaseDuctRate();
  }
  t_vehicle_ = t_servo_ = s.t;
  telemetry_ = ControlTelemetry{};
  UpdateDemand(s.t);
  tvc_.FillTelemetry(telemetry_);
}

void OpenLoopController::TickVehicle(const SensorData& s) {
  const double dt = s.t - t_vehicle_;
  t_vehicle_ = s.t;
  UpdateDemand(s.t);
  tvc_.UpdateVehicle(s, dt);
  tvc_.FillTelemetry(telemetry_);
}

void OpenLoopController::TickServo(const SensorData& s, ActuatorCommand& out) {
  const double dt = s.t - t_servo_;
  t_servo_ = s.t;
  // The schedule is a function of time, so it is sampled at the servo rate: the joint
  // references then follow a smooth curve instead of a vehicle-rate staircase.
  UpdateDemand(s.t);
  tvc_.TickServo(s, dt, out);
  tvc_.FillTelemetry(telemetry_);
}

}  // namespace swan

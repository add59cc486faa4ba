#include "swan/control/external_control.hpp"

#include <cmath>
#include <cstdio>

#include "swan/control/open_loop.hpp"

namespace swan {

namespace {

/// One sentence: "<field> = <value> <unit> is outside [lo, hi] <unit>".
std::string OutOfRange(const char* field, double value, double lo, double hi, const char* unit) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s = %.6g %s is outside the allowed range [%.6g, %.6g] %s", field, value, unit, lo,
                hi, unit);
  return buf;
}

std::string NotFinite(const char* field, double value) {
  char buf[120];
  std::snprintf(buf, sizeof buf, "%s = %g is not a finite number", field, value);
  return buf;
}

std::string CheckPropSpeed(double n, const CommandLimits& l) {
  if (!std::isfinite(n)) return NotFinite("prop_speed", n);
  if (n > l.prop_speed_forward || n < -l.prop_speed_reverse) {
    return OutOfRange("prop_speed", n, -l.prop_speed_reverse, l.prop_speed_forward, "rev/s");
  }
  return {};
}

}  // namespace

CommandLimits CommandLimitsFrom(const TvcParams& tvc, const SpeedParams& speed, const VehicleModelParams& vehicle) {
  CommandLimits l;
  l.prop_speed_forward = PropSpeedForThrust(vehicle, speed.thrust_max);
  l.prop_speed_reverse = -PropSpeedForThrust(vehicle, -speed.reverse_ratio * speed.thrust_max);
  l.duct_rate_max = tvc.duct.duct_rate_max;
  l.voltage_max = tvc.servo.u_max;
  return l;
}

std::string CheckVehicleCommand(const VehicleCommand& c, const WristModel& wrist, const CommandLimits& limits) {
  if (!std::isfinite(c.deflection.delta_d)) return NotFinite("delta_d", c.deflection.delta_d);
  if (!std::isfinite(c.deflection.delta_r)) return NotFinite("delta_r", c.deflection.delta_r);
  LimitStatus st{};
  ApplyTiltLimit(wrist, c.deflection, &st);
  if (st == LimitStatus::kClamped) {
    const WristParams& w = wrist.params();
    char buf[240];
    if (w.limit == TiltLimitKind::kCone) {
      std::snprintf(buf, sizeof buf,
                    "thrust direction (delta_d, delta_r) = (%.4g, %.4g) deg tilts the axis %.4g deg, beyond the "
                    "wrist's cone limit of %.4g deg",
                    RadToDeg(c.deflection.delta_d), RadToDeg(c.deflection.delta_r),
                    RadToDeg(ToTiltAzimuth(c.deflection).tilt), RadToDeg(w.tilt_max));
    } else {
      std::snprintf(buf, sizeof buf,
                    "thrust direction (delta_d, delta_r) = (%.4g, %.4g) deg is outside the wrist's box limit of "
                    "+-%.4g deg (delta_d) and +-%.4g deg (delta_r)",
                    RadToDeg(c.deflection.delta_d), RadToDeg(c.deflection.delta_r), RadToDeg(w.delta_d_max),
                    RadToDeg(w.delta_r_max));
    }
    return buf;
  }
  if (std::string why = CheckPropSpeed(c.prop_speed, limits); !why.empty()) return why;
  if (c.duct == DuctCommandMode::kFixedRate) {
    if (!std::isfinite(c.duct_rate)) return NotFinite("duct_rate", c.duct_rate);
    if (std::abs(c.duct_rate) > limits.duct_rate_max) {
      return OutOfRange("duct_rate", c.duct_rate, -limits.duct_rate_max, limits.duct_rate_max, "rad/s");
    }
  }
  return {};
}

std::string CheckDriveCommand(const ActuatorCommand& c, const CommandLimits& limits) {
  static constexpr const char* kNames[3] = {"motor_voltage[0]", "motor_voltage[1]", "motor_voltage[2]"};
  for (int i = 0; i < 3; ++i) {
    const double u = c.motor_voltage[i];
    if (!std::isfinite(u)) return NotFinite(kNames[i], u);
    if (std::abs(u) > limits.voltage_max) return OutOfRange(kNames[i], u, -limits.voltage_max, limits.voltage_max, "V");
  }
  return CheckPropSpeed(c.prop_speed, limits);
}

VehicleLevelController::VehicleLevelController(const WristModel& wrist, const TvcParams& tvc,
                                               const CommandLimits& limits)
    : tvc_(wrist, tvc), limits_(limits) {}

void VehicleLevelController::Start(const SensorData& s) {
  command_ = VehicleCommand{};
  tvc_.Start(s);
  tvc_.ReleaseDuctRate();
  t_vehicle_ = t_servo_ = s.t;
  telemetry_ = ControlTelemetry{};
  tvc_.FillTelemetry(telemetry_);
}

std::string VehicleLevelController::Set(const VehicleCommand& c) {
  std::string why = CheckVehicleCommand(c, tvc_.wrist(), limits_);
  if (why.empty()) command_ = c;
  return why;
}

void VehicleLevelController::TickVehicle(const SensorData& s) {
  const double dt = s.t - t_vehicle_;
  t_vehicle_ = s.t;
  tvc_.SetDemand(command_.deflection, command_.prop_speed);
  if (command_.duct == DuctCommandMode::kFixedRate) {
    tvc_.OverrideDuctRate(command_.duct_rate);
  } else {
    tvc_.ReleaseDuctRate();
  }
  tvc_.UpdateVehicle(s, dt);
  telemetry_.thrust_ref = CalcThrustEstimate(tvc_.params().model, command_.prop_speed);
  tvc_.FillTelemetry(telemetry_);
}

void VehicleLevelController::TickServo(const SensorData& s, ActuatorCommand& out) {
  const double dt = s.t - t_servo_;
  t_servo_ = s.t;
  tvc_.TickServo(s, dt, out);
  tvc_.FillTelemetry(telemetry_);
}

void DriveLevelController::Start(const SensorData& /*s*/) {
  command_ = ActuatorCommand{};
  telemetry_ = ControlTelemetry{};
}

std::string DriveLevelController::Set(const ActuatorCommand& c) {
  std::string why = CheckDriveCommand(c, limits_);
  if (why.empty()) command_ = c;
  return why;
}

void DriveLevelController::TickServo(const SensorData& /*s*/, ActuatorCommand& out) { out = command_; }

}  // namespace swan

#pragma once
/// Telemetry rows: a fixed set of columns (docs/telemetry.md), filled once per recorder tick and
/// streamed to a sink. The simulator never holds a growing array of rows.
#include <array>
#include <span>
#include <string_view>

namespace swan {

/// Column order of telemetry.csv. SI units, angles in radians, prop_speed in rev/s.
enum class Col : int {
  kT, kX, kY, kZ, kU, kV, kW, kP, kQ, kR, kHeading, kPitch, kRoll,
  kThrust, kPropSpeed, kDeltaD, kDeltaR, kDeltaDRef, kDeltaRRef, kDuctAngle,
  kTheta1, kTheta2, kTheta3, kTheta1Ref, kTheta2Ref, kTheta3Ref,
  // Extra columns (documented in docs/telemetry.md).
  kHeadingRef, kPitchRef, kSpeedRef, kThrustRef, kPropSpeedRef, kDuctRate, kDuctAngleRef,
  kDuctRateRef, kPropTorque, kDuctTorque, kVolt1, kVolt2, kVolt3, kCurrent1, kCurrent2, kCurrent3,
  kAxisError, kCrossTrack, kLeg, kSpeed,
  // The navigation solution the controllers used, its error (estimate − truth) and the true current.
  kCurrentX, kCurrentY, kCurrentZ,
  kXEst, kYEst, kZEst, kUEst, kVEst, kWEst, kHeadingEst, kPitchEst, kRollEst,
  kCurrentXEst, kCurrentYEst, kCurrentZEst,
  kXErr, kYErr, kZErr, kUErr, kVErr, kWErr, kHeadingErr, kPitchErr, kRollErr,
  kCurrentXErr, kCurrentYErr, kCurrentZErr, kNavHealth,
  // Drive fault detection (docs/faults.md).
  kFaultDrive, kFaultClass,
  kCount
};

inline constexpr std::array<std::string_view, static_cast<int>(Col::kCount)> kColumnNames{
    "t", "x", "y", "z", "u", "v", "w", "p", "q", "r", "heading", "pitch", "roll",
    "thrust", "prop_speed", "delta_d", "delta_r", "delta_d_ref", "delta_r_ref", "duct_angle",
    "theta1", "theta2", "theta3", "theta1_ref", "theta2_ref", "theta3_ref",
    "heading_ref", "pitch_ref", "speed_ref", "thrust_ref", "prop_speed_ref", "duct_rate",
    "duct_angle_ref", "duct_rate_ref", "prop_torque", "duct_torque", "volt1", "volt2", "volt3",
    "current1", "current2", "current3", "axis_error", "cross_track", "leg", "speed",
    "current_x", "current_y", "current_z",
    "x_est", "y_est", "z_est", "u_est", "v_est", "w_est", "heading_est", "pitch_est", "roll_est",
    "current_x_est", "current_y_est", "current_z_est",
    "x_err", "y_err", "z_err", "u_err", "v_err", "w_err", "heading_err", "pitch_err", "roll_err",
    "current_x_err", "current_y_err", "current_z_err", "nav_health",
    "fault_drive", "fault_class"};

using TelemetryRow = std::array<double, static_cast<int>(Col::kCount)>;

/// Receives telemetry rows. Implementations (CSV file, numpy buffers) live outside swan::sim.
class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  virtual void Write(const TelemetryRow& row) = 0;
};

}  // namespace swan

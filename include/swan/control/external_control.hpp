#pragma once
/// The caller's controller in SWAN's loop, at two levels (docs/simulation.md "Your own controller"):
///   - vehicle level: the caller gives the thrust direction (δd*, δr*, roll-free frame), the
///     propeller speed n* and the duct (SWAN's torque balance, or a fixed duct rate); SWAN's
///     thrust-vector control (allocation, servo loops, torque balance) does the rest;
///   - drive level: the caller gives the three motor voltages and n*; nothing of SWAN's control runs.
/// Both are Controllers, so the simulator treats them as it treats SWAN's own. A command is
/// checked when it is given (CheckVehicleCommand, CheckDriveCommand): a non-finite or out-of-range
/// command is refused with the reason and the last accepted one stays in force.
#include <string>

#include "swan/common/signals.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/speed.hpp"
#include "swan/control/thrust_vector_control.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// How the duct is driven under a vehicle-level command.
enum class DuctCommandMode {
  kBalance,    ///< SWAN's torque balance and roll loop (the scenario's controller.tvc.duct)
  kFixedRate,  ///< the caller's duct rate σ̇* [rad/s]
};

/// A vehicle-level set-point, held until the next one.
struct VehicleCommand {
  Deflection deflection{};  ///< (δd*, δr*) in the roll-free frame [rad]
  double prop_speed{0.0};   ///< n* [rev/s]
  DuctCommandMode duct{DuctCommandMode::kBalance};
  double duct_rate{0.0};  ///< σ̇* [rad/s], used with kFixedRate
};

/// The ranges a command must lie in: the ones SWAN's own controller never leaves.
struct CommandLimits {
  double prop_speed_forward{0.0};  ///< largest n* [rev/s]: n at speed.thrust_max (controller's K_T, ρ, D)
  double prop_speed_reverse{0.0};  ///< largest −n* [rev/s]: n at reverse_ratio·thrust_max
  double duct_rate_max{0.0};       ///< |σ̇*| limit [rad/s] (controller.tvc.duct.duct_rate_max)
  double voltage_max{0.0};         ///< |u_i| limit [V] (controller.tvc.servo.u_max)
};

CommandLimits CommandLimitsFrom(const TvcParams& tvc, const SpeedParams& speed, const VehicleModelParams& vehicle);

/// "" when `c` can be flown; otherwise one sentence naming the field, its value and the range:
/// every number finite, the thrust direction inside the wrist's tilt limit (cone or box), n* and
/// σ̇* inside `limits`.
std::string CheckVehicleCommand(const VehicleCommand& c, const WristModel& wrist, const CommandLimits& limits);
/// The same for a drive-level command: the three voltages within ±voltage_max, n* as above.
std::string CheckDriveCommand(const ActuatorCommand& c, const CommandLimits& limits);

/// SWAN's thrust-vector control under the caller's vehicle-level set-points.
class VehicleLevelController final : public Controller {
 public:
  VehicleLevelController(const WristModel& wrist, const TvcParams& tvc, const CommandLimits& limits);

  /// Starts from the zero command: thrust along the hull, n* = 0, torque balance on.
  void Start(const SensorData& s) override;
  void TickVehicle(const SensorData& s) override;
  void TickServo(const SensorData& s, ActuatorCommand& out) override;
  const ControlTelemetry& telemetry() const override { return telemetry_; }

  /// Takes effect at the next vehicle tick. Returns "" when accepted, else the reason (the
  /// command in force does not change).
  std::string Set(const VehicleCommand& c);
  const VehicleCommand& command() const { return command_; }
  const ThrustVectorControl& tvc() const { return tvc_; }
  const CommandLimits& limits() const { return limits_; }

 private:
  ThrustVectorControl tvc_;
  CommandLimits limits_;
  VehicleCommand command_{};
  ControlTelemetry telemetry_{};
  double t_vehicle_{0.0};
  double t_servo_{0.0};
};

/// The caller's motor voltages and propeller speed, passed through at every servo tick.
class DriveLevelController final : public Controller {
 public:
  explicit DriveLevelController(const CommandLimits& limits) : limits_(limits) {}

  /// Starts from zero voltages and n* = 0.
  void Start(const SensorData& s) override;
  void TickVehicle(const SensorData& /*s*/) override {}
  void TickServo(const SensorData& s, ActuatorCommand& out) override;
  /// Zero references: at the drive level SWAN knows no thrust-direction or joint reference.
  const ControlTelemetry& telemetry() const override { return telemetry_; }

  /// Takes effect at the next servo tick. Returns "" when accepted, else the reason.
  std::string Set(const ActuatorCommand& c);
  const ActuatorCommand& command() const { return command_; }
  const CommandLimits& limits() const { return limits_; }

 private:
  CommandLimits limits_;
  ActuatorCommand command_{};
  ControlTelemetry telemetry_{};
};

}  // namespace swan

#pragma once
/// Drive fault detection on the vehicle side (docs/faults.md, math.md §5.1): each drive's encoder
/// rate and current against what its command and the motor model predict, at the servo rate.
///   voltage residual  r_u = u_cmd − R̂ ī − K̂_ω i_g θ̄̇ − L̂ Δi/Δt
///     (the armature equation integrated over the servo period: u_cmd held, ī and θ̄̇ the means of
///     the samples at its two ends, Δi their difference)
///   runaway:  |r_u| > voltage_residual for `persistence` (the amplifier does not do what it is told)
///   stuck:    |θ̇| < stuck_rate while K̂_m |i| > stuck_torque_ratio · M̂_r for `persistence`
///             (a torque the friction cannot hold, and no motion)
/// The first fault found is latched: one drive, one class, the time it was decided.
#include <array>
#include <cstdint>
#include <span>

#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/signals.hpp"
#include "swan/control/tvc_params.hpp"

namespace swan {

enum class DriveFaultClass : std::uint8_t { kNone = 0, kStuck = 1, kRunaway = 2 };
inline constexpr std::array<EnumName<DriveFaultClass>, 3> kDriveFaultClassNames{{
    {DriveFaultClass::kNone, "none"}, {DriveFaultClass::kStuck, "stuck"}, {DriveFaultClass::kRunaway, "runaway"}}};

/// YAML block `controller.fault_detection`.
struct DriveMonitorParams {
  bool enabled{true};
  double persistence{0.04};         ///< a residual must stay over its threshold this long [s]
  double stuck_rate{0.01};          ///< |θ̇| below this is "not moving" [rad/s, joint side]
  double stuck_torque_ratio{3.0};   ///< K̂_m|i| above this many times M̂_r is "pushing hard" [-]
  double voltage_residual{7.2};     ///< |r_u| above this is an amplifier fault [V] (0.3 u_max)
  double motor_inductance{4e-3};    ///< L̂, the monitor's estimate of the armature inductance [H]

  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled, {.doc = "watch the three drives for stuck and runaway faults and switch to the degraded mode when one is found", .source = "docs/faults.md"});
    v.Field("persistence", persistence, {.unit = "s", .bounds = {0.002, 0.4}, .doc = "time a residual must stay beyond its threshold before a fault is decided", .source = "docs/faults.md (false-alarm margin)", .range_source = "at least two servo periods at the default 1 kHz, so one noisy sample never decides; at most 0.4 s, within which a stuck drive must be found before the wrist leaves its working mode (docs/faults.md)"});
    v.Field("stuck_rate", stuck_rate, {.unit = "rad/s", .bounds = ranges::ShaftRate(), .doc = "joint rate below which a drive counts as not moving", .source = "docs/faults.md"});
    v.Field("stuck_torque_ratio", stuck_torque_ratio, {.unit = "", .bounds = {1.0, 100.0}, .doc = "motor torque K_m|i|, in units of the estimated dry friction M_r, above which a drive that does not move is stuck", .source = "docs/faults.md", .range_source = "a drive that does not move while pushing with at least its own dry friction (ratio 1) may be stuck; 100 times it is beyond any torque the amplifier can give"});
    v.Field("voltage_residual", voltage_residual, {.unit = "V", .bounds = ranges::Electric(), .doc = "armature-equation residual u - R i - L di/dt - K_w w beyond which the amplifier is faulty (runaway)", .source = "docs/faults.md"});
    v.Field("motor_inductance", motor_inductance, {.unit = "H", .bounds = ranges::MotorConstant(true), .doc = "the monitor's estimate of the armature inductance L", .source = "paper"});
  }
};

struct DriveDiagnosis {
  DriveFaultClass kind{DriveFaultClass::kNone};
  int drive{-1};            ///< 0..2, −1 while none
  double time{0.0};         ///< when the fault was decided [s]
  Vec3 voltage_residual{Vec3::Zero()};  ///< r_u of the last tick [V]
};

class DriveMonitor {
 public:
  DriveMonitor(const DriveMonitorParams& p, const ControllerModelParams& model, const ServoParams& servo);
  void Reset();
  /// One servo tick: the drives' sensors and the voltages commanded at the previous tick (in
  /// force since then), dt since that tick [s]. Never allocates.
  const DriveDiagnosis& Update(const SensorData& s, const Vec3& u_prev, double dt);
  const DriveDiagnosis& diagnosis() const { return d_; }
  bool faulted() const { return d_.kind != DriveFaultClass::kNone; }

 private:
  DriveMonitorParams p_;
  ControllerModelParams m_;
  double stuck_current_;
  DriveDiagnosis d_{};
  Vec3 stuck_for_{Vec3::Zero()}, runaway_for_{Vec3::Zero()};  // time over each threshold [s]
  Vec3 last_current_{Vec3::Zero()}, last_rate_{Vec3::Zero()};  // the samples at the last tick
  bool have_last_{false};
};

}  // namespace swan

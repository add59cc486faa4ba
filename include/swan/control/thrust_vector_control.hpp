#pragma once
/// Thrust-vector control: everything between a requested thrust vector and the three motor
/// voltages (math.md §8 steps 4-6). Composes the torque balance (vehicle rate), the allocation
/// (servo rate, exact three-term command D2) and one servo loop per motor. It reads SensorData
/// only: encoder angles, IMU roll and roll rate, propeller speed.
#include <array>
#include <cmath>
#include <cstdint>

#include "swan/common/signals.hpp"
#include "swan/control/allocation.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/servo.hpp"
#include "swan/control/torque_balance.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// Counters of the limits that acted since Start().
struct TvcCounters {
  AllocationCounters allocation{};
  std::int64_t servo_steps{0};
  std::int64_t servo_saturated{0};    ///< servo steps with at least one motor at ±u_max
  std::int64_t duct_rate_clamped{0};  ///< vehicle steps with the duct rate at its limit
  std::int64_t held_unreachable{0};   ///< degraded servo steps whose axis had no duct angle (σ kept)
};

class ThrustVectorControl {
 public:
  /// Throws std::invalid_argument if the parameters are unusable (non-positive gains/constants).
  ThrustVectorControl(const WristModel& wrist, const TvcParams& p);

  /// Initialises from the first sensor sample: joint references at the measured angles, duct
  /// angle σ from the wrist FK (σ = FK torsion + ϑ, roll-free frame), integrators cleared.
  void Start(const SensorData& s);

  /// Vehicle rate: thrust direction (δd*, δr*) in the roll-free frame [rad] and the propeller
  /// speed set-point n* [rev/s] (passed through to ActuatorCommand::prop_speed).
  void SetDemand(const Deflection& d, double prop_speed_ref);

  /// Vehicle rate: torque balance / roll loop → duct rates σ̇_n, σ̇_ϑ. dt [s].
  void UpdateVehicle(const SensorData& s, double dt);

  /// Servo rate: integrate σ_n, σ_ϑ, allocate θ_i*, run the three servos, write the voltages
  /// and n*. dt [s] (dt ≤ 0 holds everything and recomputes the voltages). Never allocates or throws.
  void TickServo(const SensorData& s, double dt, ActuatorCommand& out);

  /// Degraded mode after a drive fault (docs/faults.md): drive `leg` (0..2) is held where it is
  /// (its power cut, its servo off); at each servo tick the duct angle σ is solved so that the
  /// three-term command puts that joint at its measured angle (SolveDuctForHeldJoint), and the
  /// two other servos point the thrust axis. The duct no longer spins: the torque balance and the
  /// roll loop stop, and the hull takes the roll the propeller torque gives it. Permanent until
  /// Start.
  void HoldDrive(int leg);
  int held_drive() const { return held_leg_; }  ///< −1 when every drive is in use
  /// Degraded mode: whether the last servo tick found a duct angle for the demanded axis.
  bool held_solved() const { return held_solved_; }

  /// Replaces the torque balance by a fixed duct rate σ̇ [rad/s] (identification runs).
  void OverrideDuctRate(double duct_rate);
  void ReleaseDuctRate();

  /// Writes delta_d_ref, delta_r_ref, thrust_axis_ref, theta_ref, duct_angle_ref, duct_rate_ref;
  /// leaves the other fields of `t` untouched.
  void FillTelemetry(ControlTelemetry& t) const;

  double duct_angle() const { return duct_angle_ff_ + duct_angle_roll_; }  ///< σ [rad]
  double duct_angle_ff() const { return duct_angle_ff_; }                  ///< σ_n [rad]
  double duct_angle_roll() const { return duct_angle_roll_; }              ///< σ_ϑ [rad]
  double duct_rate() const { return duct_rate_ff_ + duct_rate_roll_; }     ///< σ̇* [rad/s]
  const Deflection& demand() const { return demand_; }
  double prop_speed_ref() const { return prop_speed_ref_; }
  const AllocationOutput& allocation() const { return allocator_.output(); }
  const std::array<ServoOutput, 3>& servo() const { return servo_out_; }
  const TorqueBalanceOutput& torque_balance() const { return balance_.output(); }
  const TvcCounters& counters() const { return counters_; }
  const TvcParams& params() const { return p_; }
  const WristModel& wrist() const { return allocator_.wrist(); }

 private:
  TvcParams p_;
  ThrustAllocator allocator_;
  TorqueBalance balance_;
  std::array<ServoState, 3> servo_state_{};
  std::array<ServoOutput, 3> servo_out_{};
  TvcCounters counters_{};
  Deflection demand_{};
  double prop_speed_ref_{0.0};
  double duct_angle_ff_{0.0};
  double duct_angle_roll_{0.0};
  double duct_rate_ff_{0.0};
  double duct_rate_roll_{0.0};
  int held_leg_{-1};
  bool held_solved_{true};
  bool rate_override_{false};
  double override_rate_{0.0};
  // The thrust axis of the last limited deflection, recomputed only when it changes (it changes
  // at the vehicle rate, telemetry is filled at the servo rate).
  mutable Deflection axis_of_{NAN, NAN};
  mutable Vec3 axis_ref_{Vec3::UnitX()};
};

}  // namespace swan

#pragma once
/// Drive fault detection on the vehicle side (docs/faults.md, math.md §5.1): each drive's encoder
/// rate and current against what its command and the motor model predict, at the servo rate.
///   voltage residual  r_u = u_cmd − R̂ ī − K̂_ω i_g θ̄̇ − L̂ Δi/Δt
///     (the armature equation integrated over the servo period: u_cmd held, ī and θ̄̇ the means of
///     the samples at its two ends, Δi their difference)
///   runaway:  |r_u| > voltage_residual for `persistence` (the amplifier does not do what it is told)
///   stuck:    |θ̇| < stuck_rate while K̂_m |i| > stuck_torque_ratio · M̂_r for `persistence`
///             (a torque the friction cannot hold, and no motion)
///   weak:     the shaft's mechanical equation, both sides low-passed (time constant T_w):
///               A = F[K̂_m i]                          (the torque the current should give)
///               B = Ĵ (ω_m − F[ω_m])/(T_w + Δt) + F[b̂ ω_m + M̂_r sgn ω_m]   (the torque the motion took)
///             ŝ = B/A < weak_torque_ratio for `weak_persistence`, evaluated only while the shaft
///             has turned one way faster than weak_min_rate for 3 T_w, |A| > weak_min_torque M̂_r and the
///             inertial part of B stays within weak_max_inertial_share |A| (math.md §5.1.1). M̂_r is each
///             drive's own dry friction, learned from the same two sides while the test runs (math.md §5.1.3):
///               ΔM̂ ← ΔM̂ + Δt/τ · ((A − B) sgn ω_m − ΔM̂),  τ = t_learn while t_learn < T_L0, else T_L,
///               M̂_r + ΔM̂ ∈ [0, k_M M̂_r]
///             (t_learn: the test's time on that drive; it decides only once t_learn ≥ T_L0, and from then
///             on learns only from ticks that are not below the threshold nor inside a run of them)
///             A weak drive stays in use;
///             the monitor goes on watching for a stuck or runaway drive, which then replaces it in the diagnosis.
/// A stuck or runaway fault is latched: one drive, one class, the time it was decided.
#include <array>
#include <cstdint>
#include <span>

#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/signals.hpp"
#include "swan/control/tvc_params.hpp"

namespace swan {

enum class DriveFaultClass : std::uint8_t { kNone = 0, kStuck = 1, kRunaway = 2, kWeak = 3 };
inline constexpr std::array<EnumName<DriveFaultClass>, 4> kDriveFaultClassNames{{{DriveFaultClass::kNone, "none"},
                                                                                 {DriveFaultClass::kStuck, "stuck"},
                                                                                 {DriveFaultClass::kRunaway, "runaway"},
                                                                                 {DriveFaultClass::kWeak, "weak"}}};

/// YAML block `controller.fault_detection`.
struct DriveMonitorParams {
  bool enabled{true};
  double persistence{0.04};             ///< a residual must stay over its threshold this long [s]
  double stuck_rate{0.01};              ///< |θ̇| below this is "not moving" [rad/s, joint side]
  double stuck_torque_ratio{3.0};       ///< K̂_m|i| above this many times M̂_r is "pushing hard" [-]
  double voltage_residual{7.2};         ///< |r_u| above this is an amplifier fault [V] (0.3 u_max)
  double motor_inductance{4e-3};        ///< L̂, the monitor's estimate of the armature inductance [H]
  double rotor_inertia{1e-4};           ///< Ĵ, the monitor's estimate of the inertia at the motor shaft [kg·m²]
  double weak_torque_ratio{0.75};       ///< ŝ below this is a weak drive [-]
  double weak_filter_time{0.05};        ///< T_w, low-pass time constant of both sides of the shaft equation [s]
  double weak_persistence{0.1};         ///< ŝ must stay below its threshold this long [s]
  double weak_min_rate{0.1};            ///< the test runs only while |θ̇| exceeds this [rad/s, joint side]
  double weak_min_torque{1.2};          ///< … and while |A| exceeds this many M̂_r [-]
  double weak_max_inertial_share{1.0};  ///< … and while |Ĵ ω̇_m| ≤ this share of |A| [-]
  double weak_max_pause{0.5};           ///< the weak test's evidence is held over pauses up to this long [s]
  double friction_learn_time{20.0};     ///< T_L, memory of the learned friction [s]; 0: not learned
  double friction_learn_start{1.0};     ///< T_L0, test time learned before the weak test decides [s]
  double friction_max_ratio{3.0};       ///< k_M, the learned friction stays within k_M M̂_r [-]
  double roll_max{DegToRad(8.0)};  ///< degraded mode: propeller speed limited so the static roll is half this [rad]
  double degraded_min_speed{0.2};  ///< degraded mode: top speed under that limit below which the mission ends [m/s]
  double degraded_thrust_ramp{
      4.0};  ///< degraded mode: the propeller-speed limit rises from 0 to its value over this time [s]

  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled,
            {.doc = "watch the three drives for stuck, runaway and weak faults; a stuck or runaway drive switches to "
                    "the degraded mode (one drive held)",
             .source = "docs/faults.md"});
    v.Field("persistence", persistence,
            {.unit = "s",
             .bounds = {0.002, 0.4},
             .doc = "time a residual must stay beyond its threshold before a fault is decided",
             .source = "docs/faults.md (false-alarm margin)",
             .range_source =
                 "at least two servo periods at the default 1 kHz, so one noisy sample never decides; at most 0.4 s, "
                 "within which a stuck drive must be found before the wrist leaves its working mode (docs/faults.md)"});
    v.Field("stuck_rate", stuck_rate,
            {.unit = "rad/s",
             .bounds = ranges::ShaftRate(),
             .doc = "joint rate below which a drive counts as not moving",
             .source = "docs/faults.md"});
    v.Field("stuck_torque_ratio", stuck_torque_ratio,
            {.unit = "",
             .bounds = {1.0, 100.0},
             .doc = "motor torque K_m|i|, in units of the estimated dry friction M_r, above which a drive that does "
                    "not move is stuck",
             .source = "docs/faults.md",
             .range_source = "a drive that does not move while pushing with at least its own dry friction (ratio 1) "
                             "may be stuck; 100 times it is beyond any torque the amplifier can give"});
    v.Field(
        "voltage_residual", voltage_residual,
        {.unit = "V",
         .bounds = ranges::Electric(),
         .doc = "armature-equation residual u - R i - L di/dt - K_w w beyond which the amplifier is faulty (runaway)",
         .source = "docs/faults.md"});
    v.Field("motor_inductance", motor_inductance,
            {.unit = "H",
             .bounds = ranges::MotorConstant(true),
             .doc = "the monitor's estimate of the armature inductance L",
             .source = "paper"});
    v.Field("rotor_inertia", rotor_inertia,
            {.unit = "kg*m^2",
             .bounds = ranges::ShaftInertia(true),
             .doc = "the monitor's estimate of the inertia J at the motor shaft (weak-drive test)",
             .source = "paper"});
    v.Field("weak_torque_ratio", weak_torque_ratio,
            {.unit = "",
             .bounds = {0.05, 0.99},
             .doc = "ratio of the torque the shaft's motion took to the torque the current should give, below which a "
                    "drive is weak",
             .source = "docs/faults.md (false-alarm margin)",
             .range_source = "a ratio of torques: below 1 (a healthy drive reads 1) and above 0.05, where a drive is "
                             "as good as stuck and the stuck test applies"});
    v.Field("weak_filter_time", weak_filter_time,
            {.unit = "s",
             .bounds = {0.002, 0.5},
             .doc = "low-pass time constant applied to both sides of the shaft equation in the weak-drive test",
             .source = "math.md §5.1.1",
             .range_source = "at least two servo periods at 1 kHz; at most 0.5 s, beyond which the 0.5 s detection "
                             "time cannot be met"});
    v.Field("weak_persistence", weak_persistence,
            {.unit = "s",
             .bounds = {0.002, 0.4},
             .doc = "time the torque ratio must stay below its threshold before a weak drive is decided",
             .source = "docs/faults.md",
             .range_source = "as persistence: two servo periods to 0.4 s"});
    v.Field("weak_min_rate", weak_min_rate,
            {.unit = "rad/s",
             .bounds = ranges::ShaftRate(),
             .doc = "joint rate the drive must keep, one way, for the weak-drive test to run (dry friction is known "
                    "only while slipping)",
             .source = "math.md §5.1.1"});
    v.Field("weak_min_torque", weak_min_torque,
            {.unit = "",
             .bounds = {0.5, 100.0},
             .doc = "filtered motor torque, in units of the estimated dry friction M_r, below which the weak-drive "
                    "test does not run",
             .source = "math.md §5.1.1",
             .range_source = "in units of the estimated dry friction: from half of it (below, friction dominates the "
                             "shaft equation) to 100 times, beyond any torque the amplifier gives"});
    v.Field("weak_max_inertial_share", weak_max_inertial_share,
            {.unit = "",
             .bounds = {0.05, 100.0},
             .doc = "largest inertial torque J w_dot at the motor shaft, as a share of the filtered motor torque |A|, "
                    "at which the weak-drive test runs: beyond it the torque the motion took is a small difference of "
                    "large terms and the inertia the monitor does not know (the platform's, reflected) decides it",
             .source = "math.md §5.1.1",
             .range_source = "a share of the motor torque: from 0.05 (the test runs only in nearly steady slipping) "
                             "to 100, where it never pauses"});
    v.Field("weak_max_pause", weak_max_pause,
            {.unit = "s",
             .bounds = {0.0, 5.0},
             .doc = "longest pause of the weak-drive test (the joint reversing or at rest, the shaft accelerating "
                    "hard) over which the time already spent below the torque-ratio threshold is kept; 0 restarts it "
                    "at every pause",
             .source = "math.md §5.1.1",
             .range_source = "0 (no memory over a pause) to 5 s, ten times the 0.5 s in which a weak drive is to be "
                             "found"});
    v.Field(
        "friction_learn_time", friction_learn_time,
        {.unit = "s",
         .bounds = {0.0, 3600.0},
         .doc = "memory of each drive's learned dry friction (weak-drive test) once learning has settled; 0 keeps "
                "the fixed estimate controller.servo.friction_torque",
         .source = "math.md §5.1.3",
         .range_source = "0 (not learned) to an hour, beyond any mission of this vehicle; it must be long against "
                         "the 0.5 s in which a weak drive is to be found, so a new fault is not learned as friction"});
    v.Field("friction_learn_start", friction_learn_start,
            {.unit = "s",
             .bounds = {0.0, 3600.0},
             .doc = "time of the weak-drive test over which a drive's friction is learned before the test may decide "
                    "(with learning on): until then a drive with more friction than the estimate would read as weak",
             .source = "math.md §5.1.3",
             .range_source = "0 (decide at once) to an hour, as friction_learn_time"});
    v.Field("friction_max_ratio", friction_max_ratio,
            {.unit = "",
             .bounds = {1.0, 100.0},
             .doc = "largest learned dry friction, in units of controller.servo.friction_torque; a drive that seems to "
                    "need more is read as weak",
             .source = "math.md §5.1.3",
             .range_source = "1 (friction may be learned lower only) to 100 times the estimate, beyond any torque the "
                             "amplifier can give"});
    v.Angle(
        "roll_max_deg", roll_max,
        {.unit = "deg",
         .bounds = {0.1, 45.0},
         .doc = "degraded mode (one drive held): the propeller speed is limited so that the static roll m g Y_c "
                "sin(roll) = Q_T stays at half this bound; the peak roll, which the duct swinging with the steering "
                "adds to, was measured within the bound for bounds of 8 deg and above, not at 5 deg (docs/faults.md)",
         .source = "math.md §5.1.2",
         .range_source = "a hull roll bound between 0.1 deg and 45 deg; the metacentric restoring moment is sinusoidal "
                         "and loses its stiffness towards 90 deg"});
    v.Field(
        "degraded_thrust_ramp", degraded_thrust_ramp,
        {.unit = "s",
         .bounds = {0.0, 60.0},
         .doc = "degraded mode: the propeller-speed limit of the roll bound rises linearly from 0 to its value over "
                "this time after the hold, so the roll settles quasi-statically",
         .source = "math.md §5.1.2",
         .range_source = "0 (no ramp) to 60 s, longer than any roll transient of this hull (roll period about 3 s)"});
    v.Field("degraded_min_speed", degraded_min_speed,
            {.unit = "m/s",
             .bounds = {0.0, 5.0},
             .doc = "degraded mode: if the top speed the roll-bounded thrust allows is below this, the mission ends "
                    "with status degraded_unreachable",
             .source = "math.md §5.1.2",
             .range_source = "a speed through the water between 0 and 5 m/s, the speed range of this vehicle class"});
  }
};

struct DriveDiagnosis {
  DriveFaultClass kind{DriveFaultClass::kNone};
  int drive{-1};                        ///< 0..2, −1 while none
  double time{0.0};                     ///< when the fault was decided [s]
  double torque_ratio{1.0};             ///< ŝ of that drive when a weak fault was decided [-]
  Vec3 voltage_residual{Vec3::Zero()};  ///< r_u of the last tick [V]
};

/// The false-alarm margin of a run (docs/faults.md), up to the decision of a stuck or runaway fault.
/// *_time: the longest a test stayed beyond its threshold, over its persistence time (a fault is
/// decided at 1). The other three: the largest instantaneous value of each statistic over its
/// threshold (1 = at the threshold), however briefly.
struct DriveMonitorPeaks {
  double runaway{0.0};  ///< max |r_u| / voltage_residual
  double stuck{0.0};    ///< max |i| / (stuck_torque_ratio M̂_r / K̂_m) over ticks with |θ̇| < stuck_rate
  double weak{0.0};     ///< max (1 − ŝ) / (1 − weak_torque_ratio) over ticks the test ran
  double runaway_time{0.0}, stuck_time{0.0}, weak_time{0.0};
};

class DriveMonitor {
 public:
  DriveMonitor(const DriveMonitorParams& p, const ControllerModelParams& model, const ServoParams& servo);
  void Reset();
  /// One servo tick: the drives' sensors and the voltages commanded at the previous tick (in
  /// force since then), dt since that tick [s]. Never allocates.
  const DriveDiagnosis& Update(const SensorData& s, const Vec3& u_prev, double dt);
  const DriveDiagnosis& diagnosis() const { return d_; }
  /// A fault that takes the drive out of use (stuck or runaway) was decided.
  bool faulted() const { return d_.kind == DriveFaultClass::kStuck || d_.kind == DriveFaultClass::kRunaway; }
  const DriveMonitorPeaks& peaks() const { return peaks_; }
  const DriveMonitorParams& params() const { return p_; }
  /// M̂_r, the estimate the friction learning starts from [N·m].
  double friction_estimate() const { return friction_; }
  /// Each drive's dry friction as the weak-drive test uses it, M̂_r + ΔM̂ [N·m] (math.md §5.1.3).
  Vec3 learned_friction() const { return Vec3::Constant(friction_) + friction_offset_; }

 private:
  /// One tick of the friction learning of drive k from the friction the shaft equation did not explain [N·m].
  void LearnFriction(int k, double extra_friction, double dt);
  bool learning() const { return p_.friction_learn_time > 0.0; }

  DriveMonitorParams p_;
  ControllerModelParams m_;
  double stuck_current_;
  double weak_current_;  // weak_min_torque M̂_r / K̂_m [A]
  double friction_;      // M̂_r [N·m]
  DriveDiagnosis d_{};
  DriveMonitorPeaks peaks_{};
  Vec3 stuck_for_{Vec3::Zero()}, runaway_for_{Vec3::Zero()}, weak_for_{Vec3::Zero()};  // time over each threshold [s]
  Vec3 last_current_{Vec3::Zero()}, last_rate_{Vec3::Zero()};                          // the samples at the last tick
  // Weak-drive test (math.md §5.1.1), shaft side: F[i], F[ω_m], F[b̂ ω_m + M̂_r sgn ω_m], and how
  // long the shaft has turned one way above weak_min_rate.
  Vec3 i_f_{Vec3::Zero()}, w_f_{Vec3::Zero()}, fr_f_{Vec3::Zero()}, slip_for_{Vec3::Zero()};
  // The learned friction (math.md §5.1.3): ΔM̂ per drive and the time the weak test has run on it.
  Vec3 friction_offset_{Vec3::Zero()}, learn_for_{Vec3::Zero()};
  Vec3 weak_pause_{Vec3::Zero()};  // time since the weak test last ran on each drive [s]
  bool have_last_{false};
};

}  // namespace swan

#pragma once
/// Parameters of the thrust-vector control chain (allocation, torque balance, servo loops) and of
/// the open-loop scheduled controller. YAML blocks under `controller`: `servo`, `model`,
/// `allocation`, `duct`, `open_loop` (see docs/control-tvc.md for every key).
///
/// All of these are what the CONTROLLER believes or is tuned with. The physical truth lives in the
/// plant's parameters; ControllerModelParams defaults to the same numbers (paper, math.md §9) but
/// may be mis-set on purpose to study robustness.
#include <array>
#include <limits>
#include <span>

#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"

namespace swan {

/// One PID position loop per wrist motor (math.md §5). YAML `controller.servo`.
struct ServoParams {
  double k_y{400.0};   ///< proportional gain [V per rad of joint (output) angle error]
  double t_d{0.030};   ///< derivative time [s] (30 ms: see docs/control-tvc.md, the armature inductance eats the phase
                       ///< of 5-10 ms)
  double t_f{0.001};   ///< first-order filter time constant of the derivative [s]
  double t_i{0.0};     ///< integral time [s]; 0 switches the integral action off
  double u_max{24.0};  ///< amplifier voltage limit ±u_max [V]
  bool friction_compensation{true};  ///< add (R/K_m)(M̂_r sat(ω_m*/ω_ε) + b̂ ω_m*)
  double friction_torque{0.01};      ///< M̂_r, estimated dry friction at the motor shaft [N·m]
  double friction_speed_band{0.5};   ///< ω_ε, width of the friction feed-forward ramp at the motor [rad/s]
  bool back_emf_feedforward{true};   ///< add K_ω ω_m*

  template <class V>
  void Visit(V& v) {
    v.Field("k_y", k_y,
            {.unit = "V/rad",
             .bounds = ranges::Gain(false),
             .doc = "amplifier gain: volts per radian of joint-angle error",
             .source = "paper (K_y = 400)"});
    v.Field("t_d", t_d,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "derivative time of the motor PID",
             .source = "docs/control-tvc.md (math.md §5 suggests 5-10 ms, too little once L = 4 mH is included)"});
    v.Field("t_f", t_f,
            {.unit = "s",
             .bounds = ranges::Time(false),
             .doc = "time constant of the first-order filter on the error derivative",
             .source = "[proposed] t_d/10"});
    v.Field("t_i", t_i,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "integral time of the motor PID, 0 = no integral action",
             .source = "[proposed]"});
    v.Field("u_max", u_max,
            {.unit = "V",
             .bounds = ranges::Electric(false),
             .doc = "amplifier saturation, the output is clamped to +-u_max",
             .source = "math.md §9"});
    v.Field("friction_compensation", friction_compensation,
            {.doc = "dry (and viscous) friction feed-forward from the reference motor speed",
             .source = "paper §5, math.md §5"});
    v.Field("friction_torque", friction_torque,
            {.unit = "N*m",
             .bounds = ranges::Torque(true),
             .doc = "estimated dry friction torque at the motor shaft used by the feed-forward",
             .source = "paper (M_r)"});
    v.Field("friction_speed_band", friction_speed_band,
            {.unit = "rad/s",
             .bounds = ranges::ShaftRate(false),
             .doc = "reference motor speed at which the friction feed-forward reaches its full value",
             .source = "math.md §5"});
    v.Field("back_emf_feedforward", back_emf_feedforward,
            {.doc = "back-EMF feed-forward K_w * reference motor speed", .source = "math.md §5"});
  }
};

/// The controller's estimates of the motor and propulsor constants, used only for feed-forward
/// (math.md §4, §5, §9). YAML `controller.model`.
struct ControllerModelParams {
  double motor_resistance{0.4};    ///< R [Ω]
  double torque_constant{0.02};    ///< K_m [N·m/A]
  double back_emf_constant{0.02};  ///< K_ω [V·s/rad]
  double viscous_friction{1e-4};   ///< b̂ at the motor shaft [N·m·s/rad]
  double gear_ratio{100.0};        ///< i_g, motor turns per joint turn [-]
  double water_density{1025.0};    ///< ρ [kg/m³]
  double prop_diameter{0.2};       ///< D [m]
  double k_t{0.15};                ///< thrust coefficient K_T [-]
  double k_q{0.015};               ///< torque coefficient K_Q [-]
  double duct_drag{0.05};          ///< K_d, duct counter-torque coefficient [N·m·s²/rad²]
  int spin_direction{
      +1};  ///< +1: n > 0 turns the screw right-handed about +t (as the plant's propeller.spin_direction)

  template <class V>
  void Visit(V& v) {
    v.Field("motor_resistance", motor_resistance,
            {.unit = "ohm",
             .bounds = ranges::Electric(false),
             .doc = "controller's estimate of the armature resistance R",
             .source = "paper"});
    v.Field("torque_constant", torque_constant,
            {.unit = "N*m/A",
             .bounds = {1e-4, ranges::kMaxMotorConstant},
             .doc = "controller's estimate of the motor torque constant K_m",
             .source = "paper",
             .range_source = "divided by (the voltage feed-forward R tau / K_m, the stuck-current threshold): at least "
                             "1e-4 N*m/A, five times below the smallest DC micro-motors (about 5e-4 N*m/A, 6 mm "
                             "class); at most the drive range (10)"});
    v.Field("back_emf_constant", back_emf_constant,
            {.unit = "V*s/rad",
             .bounds = ranges::MotorConstant(false),
             .doc = "controller's estimate of the back-EMF constant K_w",
             .source = "paper"});
    v.Field("viscous_friction", viscous_friction,
            {.unit = "N*m*s/rad",
             .bounds = ranges::Torque(true),
             .doc = "controller's estimate of the viscous friction b at the motor shaft",
             .source = "paper"});
    v.Field("gear_ratio", gear_ratio,
            {.unit = "",
             .bounds = ranges::GearRatio(),
             .doc = "controller's estimate of the gear ratio (motor speed / joint speed)",
             .source = "paper"});
    v.Field("water_density", water_density,
            {.unit = "kg/m^3",
             .bounds = ranges::Density(),
             .doc = "controller's estimate of the water density",
             .source = "paper"});
    v.Field("prop_diameter", prop_diameter,
            {.unit = "m",
             .bounds = ranges::Size(false),
             .doc = "controller's estimate of the propeller diameter D",
             .source = "paper"});
    v.Field(
        "k_t", k_t,
        {.unit = "",
         .bounds = {0.01, ranges::kMaxScrewCoefficient},
         .doc = "controller's estimate of the thrust coefficient K_T (for n*(T*))",
         .source = "math.md §9 [proposed]",
         .range_source = "divided by in the thrust-to-speed map n = sqrt(T / (rho D^4 K_T)): at least 0.01, ten times "
                         "below the open-water K_T0 of real screws (0.1 to 0.6); at most the screw-chart range (10)"});
    v.Field("k_q", k_q,
            {.unit = "",
             .bounds = ranges::ScrewCoefficient(false),
             .doc = "controller's estimate of the torque coefficient K_Q (duct feed-forward)",
             .source = "paper"});
    v.Field("duct_drag", duct_drag,
            {.unit = "N*m*s^2/rad^2",
             .bounds = {1e-5, ranges::kMaxDamping},
             .doc = "controller's estimate of the duct counter-torque coefficient K_d",
             .source = "math.md §4.2 [proposed]",
             .range_source =
                 "divided by in the duct feed-forward sigma_dot = sqrt(Q / K_d) (math.md §4.2): at least 1e-5, 5000 "
                 "times below the default, which keeps the reference duct rate for the largest torque of the drive "
                 "range (1e3 N*m) within the shaft-rate range (1e4 rad/s); at most the drag range (1e6)"});
    v.Field("spin_direction", spin_direction,
            {.bounds = {-1, 1},
             .doc = "screw handedness the controller assumes: +1 = n > 0 turns right-handed about the thrust axis, -1 "
                    "= left-handed",
             .source = "docs/control-tvc.md",
             .range_source = "a handedness: -1 or +1 (0 counts as +1)"});
  }
};

/// Thrust-command allocation (the paper's TCS). YAML `controller.allocation`.
/// The tilt limit itself (cone or box) is the wrist's (`wrist.limit`, ApplyTiltLimit).
struct AllocationParams {
  double joint_rate_max{12.0};  ///< |θ̇_i*| limit [rad/s] (joint side); 24 V no-load speed is 12 rad/s
  double rate_filter_time{
      0.002};  ///< low-pass time constant of the reference joint rate used for feed-forward [s]; 0 = raw difference

  template <class V>
  void Visit(V& v) {
    v.Field("joint_rate_max", joint_rate_max,
            {.unit = "rad/s",
             .bounds = ranges::ShaftRate(false),
             .doc = "limit on each reference joint rate; the step of all three references is scaled together",
             .source = "math.md §5 (u_max / (K_w i_g) = 12 rad/s)"});
    v.Field("rate_filter_time", rate_filter_time,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "low-pass on the finite-difference reference joint rate that feeds the servo feed-forward",
             .source = "[proposed]"});
  }
};

enum class TorqueBalanceMode {
  kOff,                 ///< duct held still (σ frozen)
  kFeedforward,         ///< σ̇ = −k_σ n only
  kFeedforwardAndRoll,  ///< feed-forward plus the roll feedback loop (math.md §4.2)
};
inline constexpr std::array<EnumName<TorqueBalanceMode>, 3> kTorqueBalanceModeNames{
    {{TorqueBalanceMode::kOff, "off"},
     {TorqueBalanceMode::kFeedforward, "feedforward"},
     {TorqueBalanceMode::kFeedforwardAndRoll, "feedforward_and_roll_feedback"}}};

/// Duct torque balance and roll loop (math.md §4.2). YAML `controller.duct`.
struct TorqueBalanceParams {
  TorqueBalanceMode mode{TorqueBalanceMode::kFeedforwardAndRoll};
  double k_roll{10.0};        ///< k_ϑ [N·m/rad]
  double k_roll_rate{6.0};    ///< k_p [N·m·s/rad]
  double k_roll_int{5.0};     ///< k_i [N·m/(rad·s)]
  double roll_int_max{0.5};   ///< |∫ϑ dt| limit [rad·s]
  double duct_rate_max{8.0};  ///< |σ̇*| limit [rad/s]

  template <class V>
  void Visit(V& v) {
    v.Enum("mode", mode, std::span<const EnumName<TorqueBalanceMode>>(kTorqueBalanceModeNames),
           {.doc = "off (duct held still), feedforward (sigma_dot = -k_sigma n), feedforward_and_roll_feedback",
            .source = "math.md §4.2"});
    v.Field("k_roll", k_roll,
            {.unit = "N*m/rad",
             .bounds = ranges::Gain(true),
             .doc = "roll-angle gain of the demanded roll moment",
             .source = "[proposed]"});
    v.Field("k_roll_rate", k_roll_rate,
            {.unit = "N*m*s/rad",
             .bounds = ranges::Gain(true),
             .doc = "roll-rate gain of the demanded roll moment",
             .source = "[proposed]"});
    v.Field("k_roll_int", k_roll_int,
            {.unit = "N*m/(rad*s)",
             .bounds = ranges::Gain(true),
             .doc = "integral gain of the demanded roll moment (absorbs K_Q/K_d model error)",
             .source = "[proposed]"});
    v.Field(
        "roll_int_max", roll_int_max,
        {.unit = "rad*s", .bounds = ranges::Gain(true), .doc = "limit on the roll integral", .source = "[proposed]"});
    v.Field("duct_rate_max", duct_rate_max,
            {.unit = "rad/s",
             .bounds = ranges::ShaftRate(false),
             .doc = "limit on the commanded duct rate (motors run up to ~1.4x the duct rate at 25 deg tilt)",
             .source = "math.md §3.4, §4.2"});
  }
};

/// Everything between a thrust-vector request and the motor voltages. Visit() declares the
/// groups servo/model/allocation/duct; call it from inside the `controller` group.
struct TvcParams {
  ServoParams servo;
  ControllerModelParams model;
  AllocationParams allocation;
  TorqueBalanceParams duct;

  template <class V>
  void Visit(V& v) {
    v.Group("servo", servo);
    v.Group("model", model);
    v.Group("allocation", allocation);
    v.Group("duct", duct);
  }
};

enum class PropScheduleMode { kSpeed, kThrust };
inline constexpr std::array<EnumName<PropScheduleMode>, 2> kPropScheduleModeNames{
    {{PropScheduleMode::kSpeed, "speed"}, {PropScheduleMode::kThrust, "thrust"}}};

enum class DeflectionScheduleMode { kConstant, kSine };
inline constexpr std::array<EnumName<DeflectionScheduleMode>, 2> kDeflectionScheduleModeNames{
    {{DeflectionScheduleMode::kConstant, "constant"}, {DeflectionScheduleMode::kSine, "sine"}}};

enum class DuctScheduleMode { kTorqueBalance, kFixedRate };
inline constexpr std::array<EnumName<DuctScheduleMode>, 2> kDuctScheduleModeNames{
    {{DuctScheduleMode::kTorqueBalance, "torque_balance"}, {DuctScheduleMode::kFixedRate, "fixed_rate"}}};

/// Scheduled open-loop controller (identification, the paper's Fig. 4 and wobble runs).
/// YAML `controller.open_loop`. Times are scenario time (SensorData::t).
struct OpenLoopParams {
  PropScheduleMode prop_mode{PropScheduleMode::kSpeed};
  double n0{10.0};       ///< propeller speed before t_step [rev/s]
  double n1{10.0};       ///< propeller speed from t_step on [rev/s]
  double thrust0{25.0};  ///< thrust set-point before t_step (prop_mode thrust) [N]
  double thrust1{25.0};  ///< thrust set-point from t_step on [N]
  double t_step{0.0};    ///< time of the propeller step [s]

  DeflectionScheduleMode deflection_mode{DeflectionScheduleMode::kConstant};
  double delta_d{0.0};                    ///< constant δd* [rad]
  double delta_r{0.0};                    ///< constant δr* [rad]
  double sine_amplitude{DegToRad(10.0)};  ///< amplitude of the tilt sine [rad]
  double sine_frequency{0.5};             ///< [Hz]
  double sine_azimuth{0.0};    ///< azimuth of the plane of the sine about the hull axis [rad] (0 = vertical plane, δd)
  double offset_tilt{0.0};     ///< tilt of the sine's centre [rad]
  double offset_azimuth{0.0};  ///< azimuth of the sine's centre [rad]
  double sine_start{0.0};      ///< time the sine starts (before: the centre) [s]

  DuctScheduleMode duct_mode{DuctScheduleMode::kTorqueBalance};
  double duct_rate{0.0};  ///< fixed duct rate σ̇ (duct_mode fixed_rate) [rad/s]

  template <class V>
  void Visit(V& v) {
    v.Enum("prop_mode", prop_mode, std::span<const EnumName<PropScheduleMode>>(kPropScheduleModeNames),
           {.doc = "propeller schedule in speed (n0, n1) or thrust (thrust0, thrust1, converted with n*(T*))",
            .source = "math.md §4.1"});
    v.Field("n0", n0,
            {.unit = "rev/s",
             .bounds = {-40, 40},
             .doc = "propeller speed before t_step",
             .source = "[proposed]",
             .range_source =
                 "beyond the screw's default speed limit (propeller.max_speed, 25 rev/s), which then clamps it"});
    v.Field("n1", n1,
            {.unit = "rev/s",
             .bounds = {-40, 40},
             .doc = "propeller speed from t_step on",
             .source = "[proposed]",
             .range_source =
                 "beyond the screw's default speed limit (propeller.max_speed, 25 rev/s), which then clamps it"});
    v.Field("thrust0", thrust0,
            {.unit = "N",
             .bounds = {-200, 200},
             .doc = "thrust set-point before t_step",
             .source = "[proposed]",
             .range_source = "twice the largest thrust of the paper's vehicle (100 N), forward or astern"});
    v.Field("thrust1", thrust1,
            {.unit = "N",
             .bounds = {-200, 200},
             .doc = "thrust set-point from t_step on",
             .source = "[proposed]",
             .range_source = "twice the largest thrust of the paper's vehicle (100 N), forward or astern"});
    v.Field("t_step", t_step,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "time of the propeller step (n0/thrust0 -> n1/thrust1)",
             .source = "[proposed]"});
    v.Enum("deflection_mode", deflection_mode,
           std::span<const EnumName<DeflectionScheduleMode>>(kDeflectionScheduleModeNames),
           {.doc = "constant (delta_d, delta_r) or a sine of the thrust axis", .source = "paper Fig. 4"});
    v.Angle(
        "delta_d_deg", delta_d,
        {.unit = "deg",
         .bounds = {-90, 90},
         .doc = "constant delta_d request (roll-free frame)",
         .source = "[proposed]",
         .range_source = "a deflection below a right angle either way, beyond which the thrust would point sideways"});
    v.Angle(
        "delta_r_deg", delta_r,
        {.unit = "deg",
         .bounds = {-90, 90},
         .doc = "constant delta_r request (roll-free frame)",
         .source = "[proposed]",
         .range_source = "a deflection below a right angle either way, beyond which the thrust would point sideways"});
    v.Angle("sine_amplitude_deg", sine_amplitude,
            {.unit = "deg",
             .bounds = {0, 90},
             .doc = "amplitude of the thrust-axis sine",
             .source = "paper Fig. 4 (10 deg at 0.5 Hz, math.md §5)",
             .range_source = "a tilt below a right angle"});
    v.Field("sine_frequency", sine_frequency,
            {.unit = "Hz",
             .bounds = Bounds{0.0, 1e4},
             .doc = "frequency of the thrust-axis sine",
             .source = "math.md §5",
             .range_source = "up to 10 kHz: the servo loop (1 kHz by default) cannot follow beyond its Nyquist "
                             "frequency, so higher values only alias; the paper's Fig. 4 uses 0.5 Hz"});
    v.Angle("sine_azimuth_deg", sine_azimuth,
            {.unit = "deg",
             .bounds = {-360, 360},
             .doc = "azimuth of the sine's plane about the hull axis (0 = vertical plane, 90 = horizontal plane)",
             .source = "[proposed]",
             .range_source = "an angle about an axis: one turn either way, so it can be written in either convention"});
    v.Angle("offset_tilt_deg", offset_tilt,
            {.unit = "deg",
             .bounds = {0, 90},
             .doc = "tilt of the sine's centre",
             .source = "[proposed]",
             .range_source = "a tilt below a right angle"});
    v.Angle("offset_azimuth_deg", offset_azimuth,
            {.unit = "deg",
             .bounds = {-360, 360},
             .doc = "azimuth of the sine's centre",
             .source = "[proposed]",
             .range_source = "an angle about an axis: one turn either way, so it can be written in either convention"});
    v.Field("sine_start", sine_start,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "time the sine starts (before it the centre is held)",
             .source = "[proposed]"});
    v.Enum("duct_mode", duct_mode, std::span<const EnumName<DuctScheduleMode>>(kDuctScheduleModeNames),
           {.doc = "torque_balance (controller.duct) or a fixed duct rate", .source = "[proposed]"});
    v.Field("duct_rate", duct_rate,
            {.unit = "rad/s",
             .bounds = {-20, 20},
             .doc = "duct rate for duct_mode fixed_rate",
             .source = "[proposed]",
             .range_source = "2.5 times the duct rate limit the allocation applies by default (8 rad/s)"});
  }
};

}  // namespace swan

#pragma once
/// Parameters of the three wrist DC drives (YAML block `drives`) and the drive faults a scenario
/// can inject. Plain structs with defaults; keys declared through Visit() (swan/common/params.hpp).
/// Part of the plant's parameters (swan/plant/plant_params.hpp includes it); the model is in
/// swan/plant/drive.hpp. math.md §5.
#include <array>

#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// Injected drive fault (a failure of one wrist motor from a given time on).
enum class DriveFault {
  kStuck,    ///< the shaft is seized: speed forced to 0, the joint no longer moves
  kSlowed,   ///< the motor delivers only a fraction of its electromagnetic torque
  kRunaway,  ///< the amplifier drives +U_max whatever it is commanded, until its power is cut
};
inline constexpr std::array<EnumName<DriveFault>, 3> kDriveFaultNames{
    {{DriveFault::kStuck, "stuck"}, {DriveFault::kSlowed, "slowed"}, {DriveFault::kRunaway, "runaway"}}};

/// The three wrist DC drives, identical (YAML block `drives`). math.md §5. Shaft = motor side.
struct DriveParams {
  double resistance{0.4};             ///< R [Ω]
  double inductance{4e-3};            ///< L [H]
  double k_omega{0.02};               ///< back-EMF constant [V·s/rad]
  double k_m{0.02};                   ///< torque constant [N·m/A]
  double rotor_inertia{1e-4};         ///< J at the motor shaft [kg·m²]
  double gear_ratio{100.0};           ///< i_g (motor turns per joint turn) [-]
  double gear_efficiency{1.0};        ///< η_g: load torque at the shaft = τ_joint / (i_g η_g) [-]
  double viscous_friction{1e-4};      ///< b [N·m·s/rad]
  double coulomb_friction{0.01};      ///< M_c = M_r [N·m]
  double static_friction_ratio{1.0};  ///< M_s / M_c [-]
  double stick_band{0.0};             ///< optional Karnopp band D_v at the shaft [rad/s]; 0 = none (stops located)
  double voltage_limit{24.0};         ///< |u| ≤ U_max [V]
  double current_limit{0.0};          ///< |i| ≤ I_max [A]; 0 = off
  int fault_motor{0};                 ///< drive with an injected fault: 1..3, 0 = none [-]
  double fault_time{0.0};             ///< simulated time from which the fault acts [s]
  DriveFault fault_kind{DriveFault::kStuck};
  double fault_torque_scale{0.5};  ///< kSlowed: fraction of K_m i that reaches the shaft [-]

  template <class V>
  void Visit(V& v) {
    v.Field("resistance", resistance,
            {.unit = "ohm", .bounds = ranges::Electric(false), .doc = "armature resistance R", .source = "paper"});
    v.Field("inductance", inductance,
            {.unit = "H", .bounds = ranges::MotorConstant(false), .doc = "armature inductance L", .source = "paper"});
    v.Field("k_omega", k_omega,
            {.unit = "V*s/rad",
             .bounds = ranges::MotorConstant(true),
             .doc = "back-EMF constant K_omega",
             .source = "paper"});
    v.Field("k_m", k_m,
            {.unit = "N*m/A", .bounds = ranges::MotorConstant(false), .doc = "torque constant K_m", .source = "paper"});
    v.Field("rotor_inertia", rotor_inertia,
            {.unit = "kg*m^2",
             .bounds = ranges::ShaftInertia(false),
             .doc = "total inertia at the motor shaft J",
             .source = "paper"});
    v.Field("gear_ratio", gear_ratio,
            {.unit = "",
             .bounds = ranges::GearRatio(),
             .doc = "gear ratio i_g (motor angle = i_g * joint angle)",
             .source = "paper"});
    v.Field("gear_efficiency", gear_efficiency,
            {.unit = "",
             .bounds = {0.0, 1.0, true, false},
             .doc = "gear efficiency eta_g (shaft load = joint torque / (i_g eta_g))",
             .source = "math.md §3.5",
             .range_source = "an efficiency: energy conservation bounds it by 1; 0 would transmit nothing, and the "
                             "shaft load divides by it"});
    v.Field("viscous_friction", viscous_friction,
            {.unit = "N*m*s/rad",
             .bounds = ranges::Torque(true),
             .doc = "viscous friction b at the shaft",
             .source = "paper"});
    v.Field("coulomb_friction", coulomb_friction,
            {.unit = "N*m",
             .bounds = ranges::Torque(true),
             .doc = "dry (Coulomb) friction M_c = M_r at the shaft",
             .source = "paper"});
    v.Field("static_friction_ratio", static_friction_ratio,
            {.unit = "",
             .bounds = {1.0, 10.0},
             .doc = "static/Coulomb friction ratio M_s/M_c",
             .source = "math.md §5",
             .range_source = "static friction is at least the Coulomb friction (M_s >= M_c, math.md §5); geared DC "
                             "drives measure 1 to 2, so 10 is far beyond"});
    v.Field("stick_band", stick_band,
            {.unit = "rad/s",
             .bounds = ranges::ShaftRate(true),
             .doc = "optional Karnopp stick band D_v at the shaft: a slipping shaft slower than D_v whose torque the "
                    "stiction holds is set to rest; 0 = no band (stops, reversals and break-aways are located inside "
                    "the motor sub-step)",
             .source = "math.md §5, docs/plant.md"});
    v.Field("voltage_limit", voltage_limit,
            {.unit = "V",
             .bounds = ranges::Electric(false),
             .doc = "amplifier output limit U_max",
             .source = "math.md §9 [proposed]"});
    v.Field("current_limit", current_limit,
            {.unit = "A",
             .bounds = ranges::Electric(true),
             .doc = "amplifier current limit I_max (0 = off)",
             .source = "math.md §5 [proposed]"});
    v.Field("fault_motor", fault_motor,
            {.bounds = {0, 3},
             .doc = "fault injection: drive 1..3 that fails at fault_time (0 = no fault)",
             .source = "docs/reliability.md",
             .range_source = "the wrist has three drives; 0 = no fault"});
    v.Field("fault_time", fault_time,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "simulated time from which the injected drive fault acts",
             .source = "docs/reliability.md"});
    v.Enum("fault_kind", fault_kind, std::span<const EnumName<DriveFault>>(kDriveFaultNames),
           {.doc = "injected fault: stuck (shaft seized, speed forced to 0), slowed (only fault_torque_scale of the "
                   "motor torque K_m i reaches the shaft) or runaway (the amplifier drives +voltage_limit whatever it "
                   "is commanded, until the controller cuts the drive's power)",
            .source = "docs/reliability.md"});
    v.Field("fault_torque_scale", fault_torque_scale,
            {.unit = "",
             .bounds = {0.0, 1.0},
             .doc = "slowed fault: fraction of the electromagnetic torque K_m i that still drives the shaft",
             .source = "docs/reliability.md",
             .range_source = "a fraction of the healthy torque: a slowed drive delivers between none and all of it"});
  }
};

}  // namespace swan

#pragma once
/// The wrist drive's servo loop, broken at the amplifier voltage (analysis.md §3, math.md §12.2 -
/// §12.3): the motor from voltage to joint angle, sampled by a zero-order hold at the servo period,
/// times the servo PID as StepServo computes it, times an optional computation delay. The motor
/// part is built two ways: from its transfer function, and by central differences of the plant's
/// own drive step (StepDrive) about a slipping operating point.
#include <vector>

#include "swan/analysis/loop_report.hpp"
#include "swan/analysis/lti.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/plant/drive_params.hpp"

namespace swan {

class PlantModel;
struct ScenarioModel;

/// θ(s)/u(s) = K_m / (i_g s ((L s + R)(J s + b) + K_m K_ω)), J = rotor inertia + load_inertia (both
/// at the motor shaft), as a continuous transfer function (output: joint angle [rad]; input [V]).
StateSpace MotorTransferFunction(const DriveParams& p, double load_inertia = 0.0);

/// The moving frame's inertia (duct, fins, platform: `duct.inertia_axial`, `inertia_transverse`)
/// reflected to each motor shaft at the wrist's home pose: the diagonal of J⁻ᵀ I_s J⁻¹ divided by
/// i_g² η_g [kg·m²] (math.md §12.2). The plant applies it as a load torque, not as inertia of the
/// drive, so the servo loop leaves it out; this measures what it would change.
Eigen::Vector3d ReflectedLoadInertia(const PlantModel& m);

/// How the plant's drive step is linearised (LineariseDriveStep).
struct DriveLinearisationOptions {
  double shaft_speed{20.0};    ///< slipping operating point ω_m0 > 0 at the shaft [rad/s]
  double relative_step{1e-4};  ///< central-difference step, relative to max(1, |x0|) of each variable
};

/// The drive over one servo period (steps_per_period calls of StepDrive with the voltage held, no
/// load) linearised by central differences about the steady slipping point ω_m0: a sampled system
/// with states (i, ω_m, θ_m), input u [V], output the joint angle θ_m / i_g [rad].
StateSpace LineariseDriveStep(const PlantModel& m, int steps_per_period, double period,
                              const DriveLinearisationOptions& options = {});

/// StepServo's PID (filtered derivative, integral when t_i > 0) from the error e [rad] to the
/// voltage u [V], sampled with the servo period: states (e_prev, ė_f, I). math.md §12.3.
StateSpace ServoPid(const ServoParams& p, double period);

/// The loop broken at the amplifier input: L = C(z) P(z) z^−delay_samples (P sampled at the servo
/// period, output joint angle; C = ServoPid), for unit negative feedback.
StateSpace ServoLoop(const StateSpace& sampled_motor, const ServoParams& p, int delay_samples);

/// The drive servo CLOSED around its joint angle, from the joint reference θ* (one value a servo
/// tick) to the joint angle θ sampled at the tick, linear about a slipping point (math.md §12.3):
/// StepServo's PID on the error (the reference step passes through its derivative), and the
/// feed-forward of the reference rate the allocation passes on (the finite difference of θ*
/// through the low-pass `rate_filter_time`, times i_g (K_ω + R b̂/K_m); the dry-friction ramp is
/// saturated while slipping, so it does not vary). The voltage limit and the joint rate limit are
/// left out. With three identical drives the wrist's deflection follows its command through this
/// loop (the kinematic Jacobian cancels), so it models the deflection servo of the attitude loops
/// (LoopTiming::ServoModel::kLinearisedLoop). Input "theta_ref", output "theta".
StateSpace ServoClosedLoop(const StateSpace& sampled_motor, const ServoParams& p, const ControllerModelParams& m,
                           const AllocationParams& allocation);

/// A scenario's drive (the three share one parameter set) over one servo period: LineariseDriveStep
/// at the servo period with the plant's motor sub-steps.
StateSpace ScenarioSampledMotor(const ScenarioModel& model);

/// ServoClosedLoop of a scenario's drives at its servo period (P from the plant's drive step).
StateSpace ScenarioServoClosedLoop(const ScenarioModel& model);

/// The three drives' servo loops of a scenario at its parameters (P from the plant's drive step),
/// each without and with a one-sample computation delay: six reports.
std::vector<LoopReport> ServoLoopReports(const ScenarioModel& model);

}  // namespace swan

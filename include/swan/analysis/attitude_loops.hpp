#pragma once
/// The heading and pitch loops of the attitude blocks (control/attitude.hpp) closed around the
/// linearised vehicle (swan/analysis/vehicle_linear.hpp): the continuous characteristic
/// polynomial of docs/guidance.md §2.2, the closed-loop poles with the derivative filter and a
/// servo lag, the sampled loop (ZOH, the blocks' exact discretisation, one-sample delay), its
/// step response, and the open-loop frequency response L(jω) (docs/linearization.md §5, §6).
#include <complex>
#include <functional>
#include <vector>

#include "swan/analysis/vehicle_linear.hpp"
#include "swan/control/attitude.hpp"

namespace swan {

enum class AttitudeAxis {
  kHeading,  ///< δr → heading φ (rate q); δr* = +C_φ(e)
  kPitch,    ///< δd → pitch ψ (rate r); δd* = −C_ψ(e)
};

/// How the wrist servo between the deflection command δ* and the deflection δ is modelled.
enum class ServoModel {
  kFirstOrderLag,   ///< 1/(1 + τ_s s), τ_s = LoopTiming::servo_lag
  kLinearisedLoop,  ///< LoopTiming::servo_loop, the drive servo closed loop at the servo period
};

/// What surrounds the PID in the loop.
struct LoopTiming {
  double sample_time{0.01};  ///< controller period [s] (vehicle_rate 100 Hz)
  ServoModel servo_model{ServoModel::kFirstOrderLag};
  double servo_lag{0.03};  ///< first-order lag of the deflection servo τ_s [s] (0: none)
  /// For kLinearisedLoop: δ* → δ as the sampled servo closed loop (ServoClosedLoop of
  /// swan/analysis/servo_loop.hpp), its period dividing sample_time; δ* is held over the vehicle
  /// period and the vehicle sees δ held over each servo period (docs/linearization.md §6). Used
  /// by DiscreteAttitudeLoop and AttitudeOpenLoop; the continuous forms keep the lag.
  StateSpace servo_loop{};
  bool one_sample_delay{true};  ///< the command computed at sample k acts from sample k + 1
  /// Pure delay used by the continuous L(jω) for sampling and computation: one sample plus the
  /// ZOH's half sample (docs/guidance.md §2.3 uses 15 ms at 100 Hz) [s].
  double delay{0.015};
};

/// The axis's two states (rate, angle) cut out of a vehicle model with C = I: rate' = a·rate +
/// k·angle + b·δ, angle' = c·rate (docs/linearization.md §5).
LinearModel AxisChannel(const LinearModel& vehicle, AttitudeAxis axis);

/// Monic characteristic polynomial (s³ + a2 s² + a1 s + a0, highest power first) of the PID with a
/// pure derivative on a two-state channel (docs/guidance.md §2.2).
std::vector<double> ContinuousCharacteristic(const LinearModel& channel, AttitudeAxis axis,
                                             const AttitudeBlockParams& gains);
/// Roots of a polynomial given highest power first (companion matrix).
std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& coefficients);

/// Closed-loop continuous model (plant + servo lag + PID with its filter; the other inputs held),
/// input: the set-point of the angle, outputs: the plant's outputs then the deflection command.
LinearModel ContinuousAttitudeLoop(const LinearModel& plant, AttitudeAxis axis, const AttitudeBlockParams& gains,
                                   double servo_lag);
/// Sampled closed loop: ZOH of plant + servo at timing.sample_time, the block's exact discrete
/// PID (AttitudeBlock::Update, error form), the optional one-sample delay; dt = sample_time.
LinearModel DiscreteAttitudeLoop(const LinearModel& plant, AttitudeAxis axis, const AttitudeBlockParams& gains,
                                 const LoopTiming& timing);
/// Poles of a model: eigenvalues of A, mapped to s = ln(z)/dt for a sampled one [1/s].
std::vector<std::complex<double>> Poles(const LinearModel& model);
/// Response of the angle (row of the plant output) to a set-point step of `amplitude` at t = 0,
/// sampled at the model's dt, `samples` values (first at t = 0), from rest. With derivative_kick
/// the step passes through the D term (a set-point step of a running block, both derivative
/// forms); without it the filter starts at the error, as AttitudeBlock's first call does.
std::vector<double> StepResponse(const LinearModel& discrete_loop, AttitudeAxis axis, double amplitude, int samples,
                                 bool derivative_kick = true);

/// The set-point reference model of AttitudeParams::reference as the controller samples it at dt
/// (ReferenceModel): the continuous ω_n²/(s² + 2ζω_n s + ω_n²) under a zero-order hold, with the
/// output taken after the step that the newest input acts over (y_k = C(Φ x_k + Γ u_k)), so it
/// has a direct feed-through and no sample of delay. Requires p.enabled().
StateSpace DiscreteReferenceModel(const AttitudeReferenceParams& p, double dt);
/// StepResponse of the loop behind the reference model: the response of the angle to a set-point
/// step that the reference model shapes (docs/linearization.md §6.1).
std::vector<double> ShapedStepResponse(const LinearModel& discrete_loop, AttitudeAxis axis,
                                       const AttitudeReferenceParams& p, double amplitude, int samples);

/// Open-loop frequency response L(jω) = C(jω) S(jω) e^{−jωτ} G(jω), with the sign of the
/// deflection folded in so that the loop closes as 1 + L (negative feedback).
std::function<std::complex<double>(double)> OpenLoopResponse(const LinearModel& plant, AttitudeAxis axis,
                                                             const AttitudeBlockParams& gains,
                                                             const LoopTiming& timing);

/// The loop of one attitude block broken at its deflection command δ*, as a sampled SISO model
/// for ComputeMargins (docs/analysis.md §8): the block's discrete PID (AttitudeBlock::Update,
/// error form, the sign of the deflection folded in), the optional one-sample delay, and the
/// channel with its servo lag behind a ZOH at timing.sample_time. Closed by u = r − y it has the
/// poles of DiscreteAttitudeLoop.
StateSpace AttitudeOpenLoop(const LinearModel& plant, AttitudeAxis axis, const AttitudeBlockParams& gains,
                            const LoopTiming& timing);

}  // namespace swan

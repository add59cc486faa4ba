#pragma once
/// Attitude control: two identical blocks on heading φ and pitch ψ (paper §6.1, Fig. 9; math.md §8).
///
/// Each block is the paper's correcting device W(s) = (T1 s² + T2 s + 1)/s followed by the
/// saturating amplifier (linear gain K_y, limit ±output_max):
///   u = K_y · (T1 · s/(1 + T_f s) + T2 + 1/s) · e
/// The pure differentiator of the paper is filtered with time constant T_f. The discrete form is
/// exact for an error held constant over each step (zero-order hold): the filter state relaxes by
/// exp(−dt/T_f) and the integrator adds e·dt.
///
/// The paper's gains (T1 = 0.02, T2 = 0.06, K_y = 10) give an UNSTABLE closed loop in this model
/// (Routh–Hurwitz, docs/guidance.md §2); the defaults are gains placed for a 1 rad/s, ζ = 0.8
/// loop. The paper's set stays available as AttitudeParams::Paper() and can be written explicitly
/// in a scenario; whatever gains a scenario gives are used as given.
#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/control/reference_model.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// Gains and limits of one attitude block (YAML `controller.attitude.heading` / `.pitch`).
struct AttitudeBlockParams {
  double t1{4.2};                     ///< T1, derivative time constant of W(s) [s²] (times K_y: D gain)
  double t2{3.6};                     ///< T2, proportional time constant of W(s) [s]
  double k_y{0.49};                   ///< K_y, linear gain of the amplifier [1/s]
  double t_f{0.03};                   ///< derivative filter time constant T_f [s]
  double output_max{DegToRad(25.0)};  ///< amplifier saturation ±δ_max [rad]

  template <class V>
  void Visit(V& v) {
    v.Field("t1", t1,
            {.unit = "s^2",
             .bounds = ranges::Gain(true),
             .doc = "T1 of W(s) = (T1 s^2 + T2 s + 1)/s; derivative gain is K_y*T1 (paper: 0.02)",
             .source = "docs/guidance.md §2 pole placement"});
    v.Field("t2", t2,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "T2 of W(s); proportional gain is K_y*T2 (paper: 0.06)",
             .source = "docs/guidance.md §2 pole placement"});
    v.Field("k_y", k_y,
            {.unit = "1/s",
             .bounds = ranges::Gain(true),
             .doc = "linear gain of the saturating amplifier; integral gain is K_y (paper: 10)",
             .source = "docs/guidance.md §2 pole placement"});
    v.Field("t_f", t_f,
            {.unit = "s",
             .bounds = {0.0, 1.0, true, false},
             .doc = "time constant of the derivative filter s/(1 + T_f s)",
             .source = "math.md §8",
             .range_source = "positive, because the filter divides by it; a derivative filter slower than 1 s would "
                             "cancel the derivative action of loops whose time constants are seconds (math.md §8)"});
    v.Angle("output_max_deg", output_max,
            {.unit = "deg",
             .bounds = {0, 90, true, true},
             .doc = "saturation of the amplifier output (deflection demand)",
             .source = "paper",
             .range_source = "a deflection demand below a right angle, beyond which the thrust would point sideways"});
  }
};

/// Where the D term of the attitude blocks comes from (docs/guidance.md §2, "Derivative").
enum class AttitudeDerivative {
  kRates,  ///< filtered rate of the set-point minus the filtered angle rate from the body rates
  kError,  ///< filtered derivative of the angle error (the paper's literal W(s) on e)
};
inline constexpr std::array<EnumName<AttitudeDerivative>, 2> kAttitudeDerivativeNames{
    {{AttitudeDerivative::kRates, "rates"}, {AttitudeDerivative::kError, "error"}}};

/// Both attitude blocks plus the thrust-dependent logic (YAML `controller.attitude`).
struct AttitudeParams {
  AttitudeBlockParams heading{};  ///< block C_φ → δr*
  AttitudeBlockParams pitch{};    ///< block C_ψ → δd*
  double freeze_thrust{2.0};      ///< below this |T*| both integrators freeze [N]
  double schedule_thrust{25.0};   ///< T_s: outputs are scaled by T_s/|T*| (gain scheduling) [N]; 0 = off
  double schedule_max{4.0};       ///< largest gain-scheduling factor
  AttitudeDerivative derivative{AttitudeDerivative::kRates};  ///< source of the D term
  AttitudeReferenceParams reference{};                        ///< set-point shaping before both blocks (off by default)

  /// The paper's gains (T1 = 0.02, T2 = 0.06, K_y = 10) in both blocks. Unstable in this model;
  /// kept for reproducing the paper's set-up and for comparison.
  static AttitudeParams Paper() {
    AttitudeParams p;
    for (AttitudeBlockParams* b : {&p.heading, &p.pitch}) {
      b->t1 = 0.02;
      b->t2 = 0.06;
      b->k_y = 10.0;
    }
    return p;
  }

  template <class V>
  void Visit(V& v) {
    v.Group("heading", heading);
    v.Group("pitch", pitch);
    v.Group("reference", reference);
    v.Field("schedule_thrust", schedule_thrust,
            {.unit = "N",
             .bounds = ranges::Force(true),
             .doc = "gain scheduling: the attitude moment per radian of deflection is |PG|*|T|, so both block outputs "
                    "are multiplied by min(schedule_max, schedule_thrust/|T*|) (then saturated) to keep the loop gain "
                    "of the design point; 0 disables",
             .source = "docs/guidance.md §11 (design point 25 N, §2)"});
    v.Field("schedule_max", schedule_max,
            {.unit = "",
             .bounds = {1.0, 100.0},
             .doc = "largest gain-scheduling factor (the loop stays stable up to a 7.3x gain rise at 25 N, "
                    "docs/guidance.md §2)",
             .source = "docs/guidance.md §11",
             .range_source = "scheduling only raises the gains (a factor of at least 1); 100 is beyond what keeps the "
                             "loop stable at the slowest speed (docs/guidance.md §11)"});
    v.Enum("derivative", derivative, std::span<const EnumName<AttitudeDerivative>>(kAttitudeDerivativeNames),
           {.doc = "D term of both blocks: rates (rate of the set-point minus the angle rate the navigation solution's "
                   "body rates give, both through the T_f filter: sensor noise on the angle is not differentiated) or "
                   "error (the filtered derivative of the angle error, the paper's literal form)",
            .source = "docs/guidance.md §2"});
    v.Field("freeze_thrust", freeze_thrust,
            {.unit = "N",
             .bounds = ranges::Force(true),
             .doc = "below this thrust magnitude both integrators freeze (no attitude authority at T = 0)",
             .source = "math.md §8"});
  }
};

/// State of one block (plain value; Reset() zeroes it).
struct AttitudeBlockState {
  double integral{0.0};  ///< ∫e dt [rad·s]
  double filter{
      0.0};  ///< low-pass state x of the derivative filter (D = (e − x)/T_f); with rates: the last set-point r [rad]
  double rate_filter{0.0};  ///< with rates: the last angle rate ω [rad/s]
  double derivative{0.0};   ///< with rates: the filtered D term [rad/s]
  bool saturated{false};    ///< the last output was clipped
  bool initialised{false};
};

/// One PID of the paper's W(s) with filtered derivative, saturation, conditional-integration
/// anti-windup and an integrator freeze.
class AttitudeBlock {
 public:
  explicit AttitudeBlock(const AttitudeBlockParams& p) : p_(p) {}
  void Reset() { s_ = {}; }
  /// Advances by dt [s] with error e [rad] held over the step and returns the saturated output
  /// [rad]. The integrator does not move when freeze is set, nor when the output is saturated and
  /// e would drive it further into saturation. On the first call the filter starts at e (no
  /// derivative kick from the initial error).
  double Update(double e, double dt, bool freeze);
  /// The same with the D term taken from rates: D = filtered ṙ − filtered ω, where r is the
  /// set-point [rad] (an angle: its increments are wrapped) and ω the measured rate of the angle
  /// [rad/s], both through the first-order filter of time constant T_f. For noise-free signals
  /// it equals the filtered derivative of e = r − angle.
  double UpdateWithRate(double e, double reference, double rate, double dt, bool freeze);
  /// The unsaturated output the block would give for error e, integral and D term, without
  /// changing state [rad].
  double UnsaturatedOutput(double e, double integral, double derivative) const;
  const AttitudeBlockState& state() const { return s_; }
  const AttitudeBlockParams& params() const { return p_; }

 private:
  /// Integrator (with anti-windup and freeze) and saturated output for D term `derivative`.
  double Finish(double e, double derivative, double dt, bool freeze);

  AttitudeBlockParams p_;
  AttitudeBlockState s_{};
};

/// What the rate form of the D term needs besides the errors: the set-points and the measured
/// rates of heading and pitch (from the body rates by the Euler kinematics, math.md §8).
struct AttitudeRates {
  double heading_ref{0.0};   ///< φ* [rad]
  double pitch_ref{0.0};     ///< ψ* [rad]
  double heading_rate{0.0};  ///< φ̇ [rad/s]
  double pitch_rate{0.0};    ///< ψ̇ [rad/s]
};

/// φ̇ and ψ̇ from the body rates (p, q, r) at pitch ψ and roll ϑ, for R = Ry(φ)Rz(ψ)Rx(ϑ):
/// φ̇ = (q cos ϑ − r sin ϑ)/cos ψ, ψ̇ = q sin ϑ + r cos ϑ (cos ψ kept away from 0).
AttitudeRates HeadingPitchRates(const Vec3& w_b, double pitch, double roll);

/// The two blocks and the sign handling of math.md §8:
///   δr* = +sgn(T)·sat(C_φ(e_φ)),   δd* = −sgn(T)·sat(C_ψ(e_ψ)).
/// Below freeze_thrust the integrators freeze; at exactly T = 0 sgn(T) keeps its last value.
class AttitudeController {
 public:
  explicit AttitudeController(const AttitudeParams& p) : p_(p), heading_(p.heading), pitch_(p.pitch) {}
  void Reset();
  /// e_heading = wrap_π(φ* − φ), e_pitch = ψ* − ψ [rad]; thrust = T* [N]; dt [s].
  /// With `rates` and AttitudeParams::derivative = rates, the D terms come from them.
  Deflection Update(double e_heading, double e_pitch, double thrust, double dt, const AttitudeRates* rates = nullptr);
  /// Target behind (math.md §6.1): δr* = sgn(T)·turn_sign·δr,max. The heading block keeps its
  /// derivative filter tracking e_heading with its integrator frozen, so the hand-back is smooth.
  Deflection UpdateSaturatedTurn(int turn_sign, double e_heading, double e_pitch, double thrust, double dt,
                                 const AttitudeRates* rates = nullptr);
  int thrust_sign() const { return thrust_sign_; }
  const AttitudeBlock& heading_block() const { return heading_; }
  const AttitudeBlock& pitch_block() const { return pitch_; }

 private:
  bool UpdateThrustSign(double thrust);
  double StepHeading(double e, double dt, bool freeze, const AttitudeRates* rates);
  double StepPitch(double e, double dt, bool freeze, const AttitudeRates* rates);
  double ScheduleFactor(double thrust) const;
  AttitudeParams p_;
  AttitudeBlock heading_;
  AttitudeBlock pitch_;
  int thrust_sign_{+1};
};

}  // namespace swan

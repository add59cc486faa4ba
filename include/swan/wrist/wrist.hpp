#pragma once
/// Coaxial 3-RRR spherical parallel wrist (math.md §3; conventions in docs/conventions.md).
///
/// Frames: the wrist frame {s} has z_s = x_b (hull axis, forward), x_s = y_b, y_s = z_b.
/// Joint angles θ_i are measured about z_s from x_s, right-handed, absolute and multi-turn.
/// Motor coordinates q_i = θ_i − θ_i^home. R_sp is the platform (moving frame) orientation in {s};
/// the thrust axis is t_s = R_sp e_z.
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/types.hpp"

namespace swan {

enum class TiltLimitKind { kCone, kBox };
inline constexpr std::array<EnumName<TiltLimitKind>, 2> kTiltLimitNames{
    {{TiltLimitKind::kCone, "cone"}, {TiltLimitKind::kBox, "box"}}};

/// User-facing wrist geometry and limits (YAML block `wrist`). Angles in radians.
struct WristParams {
  double alpha1{kPi / 4};  ///< proximal arc u→w_i [rad]
  double alpha2{kPi / 2};  ///< distal arc w_i→v_i [rad]
  double eta0{0.0};        ///< azimuth of leg 1 on the platform [rad]
  int branch{+1};          ///< IK branch s ∈ {+1, −1}, the same for all legs
  TiltLimitKind limit{TiltLimitKind::kCone};
  double tilt_max{DegToRad(35.0)};     ///< cone limit ε_max [rad]
  double delta_d_max{DegToRad(25.0)};  ///< box limit on δd [rad]
  double delta_r_max{DegToRad(25.0)};  ///< box limit on δr [rad]

  template <class V>
  void Visit(V& v) {
    v.Angle("alpha1_deg", alpha1,
            {.unit = "deg",
             .bounds = {0, 90, true, true},
             .doc = "proximal link arc α1 (u to w_i)",
             .source = "math.md §9",
             .range_source = "an arc of a proximal link of the spherical wrist: at 0 the link has no length and at 90° "
                             "the base joints' axes degenerate; the model check also demands that the tilt limit lies "
                             "in the usable workspace (docs/wrist.md)"});
    v.Angle("alpha2_deg", alpha2,
            {.unit = "deg",
             .bounds = {0, 180, true, true},
             .doc = "distal link arc α2 (w_i to v_i)",
             .source = "math.md §9",
             .range_source = "an arc of a distal link: strictly between 0 and a half turn, where the link folds onto "
                             "itself; the workspace check (docs/wrist.md) refuses unusable combinations"});
    v.Angle("eta0_deg", eta0,
            {.unit = "deg",
             .bounds = {-180, 180},
             .doc = "azimuth of leg 1 on the platform",
             .source = "math.md §9",
             .range_source = "an azimuth: half a turn either way covers every one"});
    v.Field("branch", branch,
            {.bounds = {-1, 1},
             .doc = "IK working-mode branch s, +1 or -1",
             .source = "math.md §3.3",
             .range_source =
                 "the inverse kinematics' working mode is a sign, -1 or +1 (math.md §3.3; the model check refuses 0)"});
    v.Enum("limit", limit, std::span<const EnumName<TiltLimitKind>>(kTiltLimitNames),
           {.doc = "which tilt limit applies: cone (|tilt| <= tilt_max) or box (|delta_d|, |delta_r| each limited)",
            .source = "math.md §1.4"});
    v.Angle("tilt_max_deg", tilt_max,
            {.unit = "deg",
             .bounds = {0, 90, true, true},
             .doc = "cone limit on the thrust-axis tilt",
             .source = "math.md §9",
             .range_source = "a tilt of the thrust axis below a right angle, beyond which the thrust would point "
                             "sideways; the model check also demands that it lies in the wrist's usable workspace"});
    v.Angle("delta_d_max_deg", delta_d_max,
            {.unit = "deg",
             .bounds = {0, 90, true, true},
             .doc = "box limit on delta_d",
             .source = "paper",
             .range_source = "a deflection of the thrust axis in one plane, below a right angle, beyond which the "
                             "thrust would point sideways"});
    v.Angle("delta_r_max_deg", delta_r_max,
            {.unit = "deg",
             .bounds = {0, 90, true, true},
             .doc = "box limit on delta_r",
             .source = "paper",
             .range_source = "a deflection of the thrust axis in one plane, below a right angle, beyond which the "
                             "thrust would point sideways"});
  }
};

/// Validated, immutable wrist model. Build() finds the geometries that are unusable: parameters
/// outside their Visit bounds, a branch of 0, legs that cannot reach the home pose, a home pose or
/// tilt limit where the singularity policy fails (keys under `key_prefix`).
class WristModel {
 public:
  /// Appends a violation to `problems` for every problem found; the model is meaningful only when
  /// none was appended (the checks stop at the first stage that fails).
  static WristModel Build(const WristParams& p, std::vector<Violation>& problems, const char* key_prefix = "wrist");
  /// The same for parameters expected to be valid: throws ConfigError listing the problems.
  static WristModel Build(const WristParams& p, const char* key_prefix = "wrist");
  const WristParams& params() const { return p_; }
  double sin_a1() const { return sin_a1_; }
  double cos_a1() const { return cos_a1_; }
  double cos_a2() const { return cos_a2_; }
  const Vec3& theta_home() const { return theta_home_; }  ///< θ_i^home [rad]
  const std::array<Vec3, 3>& v0() const { return v0_; }   ///< platform joint axes at home, in platform frame
  const std::array<double, 3>& eta() const { return eta_; }
  double tilt_workspace() const { return tilt_workspace_; }  ///< largest tilt reachable at all torsions [rad]
  /// Largest tilt at which every torsion meets the singularity policy (kWristMinIndex,
  /// kWristMinInvCond), ≤ tilt_workspace() [rad]. The active tilt limit never exceeds it.
  double tilt_usable() const { return tilt_usable_; }
  /// Largest tilt reachable at SOME torsion [rad]; FK rejects solutions tilted beyond it.
  double tilt_reach_max() const { return tilt_reach_max_; }
  /// cos(tilt_reach_max() + 1°): FK's acceptance bound on R_sp(2, 2), computed once.
  double fk_min_cos_tilt() const { return fk_min_cos_tilt_; }
  /// Largest tilt the active user limit allows (cone: tilt_max; box: the corner tilt) [rad].
  double tilt_limit() const { return tilt_limit_; }
  /// Signs of B_ii and det A at home; FK accepts only solutions with the same signs.
  double home_b_sign() const { return home_b_sign_; }
  double home_det_sign() const { return home_det_sign_; }

 private:
  WristParams p_;
  double sin_a1_{}, cos_a1_{}, cos_a2_{};
  std::array<double, 3> eta_{};
  std::array<Vec3, 3> v0_{};
  Vec3 theta_home_{Vec3::Zero()};
  double tilt_workspace_{};
  double tilt_usable_{};
  double tilt_reach_max_{};
  double fk_min_cos_tilt_{};
  double tilt_limit_{};
  double home_b_sign_{-1.0};
  double home_det_sign_{-1.0};
};

/// Singularity policy (math.md §3.6 [proposed]). SolveIk scales the tilt back when z1 or z2 drop
/// below kWristMinIndex; Build refuses tilt limits where any index breaks the policy.
inline constexpr double kWristMinIndex = 0.2;      ///< refuse below: min(z1, z2)
inline constexpr double kWristMinInvCond = 0.15;   ///< refuse below: 1/κ
inline constexpr double kWristWarnInvCond = 0.25;  ///< warn below: 1/κ (for telemetry)

// ---- thrust-direction parametrisations (math.md §1.4, §3.2) ----------------------------------

/// Deflections of the thrust axis from the hull axis (paper eq. 1) [rad].
struct Deflection {
  double delta_d{0.0};  ///< in the vertical plane
  double delta_r{0.0};  ///< in the horizontal plane
};
/// Tilt ε from the hull axis and azimuth a about it, in {s} [rad].
struct TiltAzimuth {
  double tilt{0.0};
  double azimuth{0.0};
};
TiltAzimuth ToTiltAzimuth(const Deflection& d);
Deflection ToDeflection(const TiltAzimuth& ta);
/// Thrust direction in body axes, t_b = (cos δd cos δr, sin δd, cos δd sin δr).
Vec3 ThrustAxisBody(const Deflection& d);
/// Deflections of a unit thrust axis given in body axes.
Deflection DeflectionFromAxisBody(const Vec3& t_b);
/// Tilt-and-torsion orientation Rz(a) Ry(ε) Rz(σ − a) (Bonev–Gosselin).
Mat3 TiltTorsion(double azimuth, double tilt, double torsion);
/// Inverse of TiltTorsion: (a, ε, σ), with a = 0 when sin ε < 1e-9.
struct TiltTorsionAngles {
  double azimuth{0.0};
  double tilt{0.0};
  double torsion{0.0};
};
TiltTorsionAngles ToTiltTorsion(const Mat3& R_sp);

enum class LimitStatus {
  kInside,   ///< request inside the limit, used as is
  kClamped,  ///< request beyond the user limit (cone or box), brought back onto it
};
/// Applies the model's cone or box limit. Cone: ε scaled back along the same azimuth.
Deflection ApplyTiltLimit(const WristModel& m, const Deflection& request, LimitStatus* status);

// ---- inverse kinematics (math.md §3.3, §3.4) -------------------------------------------------

enum class IkStatus {
  kOk,           ///< every leg reachable at the requested orientation
  kScaledBack,   ///< unreachable or too close to a singularity: tilt shrunk along its azimuth
  kUnreachable,  ///< nothing reachable even at zero tilt (cannot happen for a built model)
};

struct IkResult {
  Vec3 theta{Vec3::Zero()};  ///< absolute multi-turn joint angles [rad]
  IkStatus status{IkStatus::kOk};
  double tilt{0.0};  ///< tilt actually used [rad] (differs from the request when scaled back)
};

/// Closed-form IK of one platform orientation R_sp. With prev_theta the result is unwrapped to the
/// representative nearest prev_theta (per leg). Never returns NaN: an unreachable orientation is
/// scaled back in tilt along its azimuth (bisection) and flagged.
/// Without prev_theta each θ_i is the representative in θ_i^home + (−π, π].
/// kUnreachable is also returned for a non-finite R_sp (θ is then θ_home or *prev_theta).
IkResult SolveIk(const WristModel& m, const Mat3& R_sp, const Vec3* prev_theta = nullptr);

/// The exact three-term command (math.md §3.4, D2): thrust direction as deflections in the
/// roll-free frame, duct angle σ and body roll ϑ →
///   θ_i = θ_i^IK(Tilt(a_L − σ, ε)) + σ − ϑ    (roll term dropped when roll = 0)
/// The tilt limit of the model is NOT applied here (call ApplyTiltLimit first).
/// Without prev_theta the orientation term is taken near θ^home, so θ is multi-turn through the
/// duct angle σ alone (σ is never wrapped). The platform orientation this commands, in {s}, is
/// Rz(−ϑ)·Tilt(a_L, ε)·Rz(σ) (see ThrustIkOrientation): FK reports the duct angle σ − ϑ.
IkResult SolveThrustIk(const WristModel& m, const Deflection& d, double duct_angle, double roll,
                       const Vec3* prev_theta = nullptr);

/// The trigonometry of a thrust direction, done once for repeated SolveThrustIk calls (a servo
/// loop re-solves the same direction at every tick while the duct angle and roll move).
struct ThrustAxisTrig {
  double c_a{1.0}, s_a{0.0};  ///< cos, sin of the azimuth a_L
  double c_e{1.0}, s_e{0.0};  ///< cos, sin of the tilt ε
  double tilt{0.0};           ///< ε [rad]
  bool finite{true};          ///< false when a deflection was NaN/inf
};
ThrustAxisTrig PrepareThrustAxis(const Deflection& d);

/// What a fixed-rate caller of SolvePreparedThrustIk may keep from one call to the next: the duct
/// angle σ and the legs' orientation terms with their cosines and sines. With it, the next call
/// moves them by exact small-angle increments (SinCosSmall, AtanSmall, common/angles.hpp) instead
/// of one sincos and three atan2. They are computed directly again after kCarryRefresh carried
/// calls, after an increment above kSmallAngle, and after a scaled-back or unreachable call
/// (CarriedAngle); the joint angles agree with those of a call without carry to a few ulps
/// (1.1e-13 rad over 40 000 calls and ten duct turns in the test).
struct ThrustIkCarry : CarriedAngle {
  double duct_angle{0.0}, cos_duct{1.0}, sin_duct{0.0};
  Vec3 orient{Vec3::Zero()};  ///< orientation terms θ_i − (σ − ϑ), each within π of θ_i^home [rad]
  Vec3 cos_orient{Vec3::Ones()}, sin_orient{Vec3::Zero()};
};

/// SolveThrustIk with the direction prepared by PrepareThrustAxis (bit-identical results without
/// a carry; with one, see ThrustIkCarry).
IkResult SolvePreparedThrustIk(const WristModel& m, const ThrustAxisTrig& axis, double duct_angle, double roll,
                               const Vec3* prev_theta = nullptr, ThrustIkCarry* carry = nullptr);

/// One drive held (stuck, or unpowered after a fault): the duct angle σ at which the three-term
/// command of `d` and roll ϑ puts leg `leg` (0..2) exactly at `theta_fixed`, so the two other
/// joints alone point the thrust axis (docs/faults.md, math.md §3.4.1). The command's leg angle
/// θ_leg(σ) = θ_leg^IK(Tilt(a_L − σ, ε)) + σ − ϑ is σ plus a 2π-periodic term, so the root
/// nearest `sigma_guess` is found by a secant iteration from it, bracketed within ±π of the
/// σ where the periodic term is ignored. `ok` is false when no root was bracketed or the IK had to
/// scale the tilt back there (the axis is outside the degraded reachable set).
struct HeldJointDuct {
  double duct_angle{0.0};    ///< σ [rad, multi-turn]
  Vec3 theta{Vec3::Zero()};  ///< the command's joint angles at that σ [rad]
  double residual{0.0};      ///< θ_leg(σ) − theta_fixed [rad]
  int iterations{0};
  bool ok{false};
};
HeldJointDuct SolveDuctForHeldJoint(const WristModel& m, const Deflection& d, double roll, int leg, double theta_fixed,
                                    double sigma_guess);

/// The thrust axes reachable with joint `leg` held at theta_held and the hull at roll ϑ
/// (math.md §3.4.1): along each of kAzimuths azimuths a_j = 2π j / kAzimuths, the largest tilt
/// ε ≤ tilt_search at which SolveDuctForHeldJoint finds a duct angle with the IK not scaled back
/// (bisection to 10⁻⁶ rad from ε = 0, which is always reachable). Never allocates.
struct HeldReachableSet {
  static constexpr int kAzimuths = 24;
  int leg{-1};                               ///< 0..2; −1 while not computed
  double theta_held{0.0};                    ///< [rad]
  double roll{0.0};                          ///< [rad]
  double tilt_search{0.0};                   ///< largest tilt tried [rad]
  std::array<double, kAzimuths> tilt_max{};  ///< per azimuth [rad]
  double tilt_min_over_azimuths{0.0};        ///< the smallest of tilt_max [rad]
  double tilt_max_over_azimuths{0.0};        ///< the largest [rad]
};
HeldReachableSet ComputeHeldReachableSet(const WristModel& m, int leg, double theta_held, double roll,
                                         double tilt_search);

/// Platform orientation R_sp commanded by SolveThrustIk for the tilt actually used.
Mat3 ThrustIkOrientation(const Deflection& d, double tilt_used, double duct_angle, double roll);

/// Motor coordinates q = θ − θ^home [rad].
inline Vec3 MotorCoordinates(const WristModel& m, const Vec3& theta) { return theta - m.theta_home(); }

std::string_view ToString(IkStatus s);  ///< "ok", "scaled_back", "unreachable"

// ---- forward kinematics (math.md §3.7) -------------------------------------------------------

enum class FkStatus {
  kOk,            ///< converged in the working mode
  kRecovered,     ///< the warm/cold Newton failed, the continuation fallback found the solution
  kNotConverged,  ///< no solution in the working mode (fault)
};

struct FkResult {
  Mat3 R_sp{Mat3::Identity()};          ///< platform orientation in {s}
  Quat q_sp{Quat::Identity()};          ///< the same as a unit quaternion
  Deflection deflection{};              ///< thrust-axis deflections (δd, δr) [rad]
  double duct_angle{0.0};               ///< duct (torsion) angle σ [rad], multi-turn consistent with θ
  double residual{0.0};                 ///< max |g_i| at the solution
  Mat3 jacobian{Mat3::Zero()};          ///< J = B⁻¹A at the solution (as CalcJacobian); zero if not converged
  Mat3 jacobian_inverse{Mat3::Zero()};  ///< J⁻¹ = A⁻¹B in closed form (non-finite at a singularity)
  double jacobian_det{0.0};             ///< det J = det A / Π B_ii; 0 if not converged
  /// Sum of the Newton steps δ (left rotation vectors, R ← exp([δ]×) R) taken from the warm start
  /// to the solution; zero unless the warm start converged. A step loop uses it to refine its
  /// next guess.
  Vec3 correction{Vec3::Zero()};
  int iterations{0};
  FkStatus status{FkStatus::kOk};
};

/// Newton FK with optional warm start, working-mode check (rejects the α2 = 90° twin) and the
/// continuation fallback.
/// Order of attempts: warm start from *R_guess (if given), cold start from Rz(c̄) (c̄ the joints'
/// common mode), then continuation from the home pose (status kRecovered). The duct angle is
/// multi-turn: σ = c̄ + wrap_π(σ(R) − c̄) with c̄ = q_1 + mean(wrap_π(q − q_1)), so adding c to all
/// θ_i adds exactly c to σ (math.md §3.4 lemma; see docs/wrist.md). On kNotConverged R_sp is the
/// start guess and residual tells how far it is from closing; never NaN for finite θ.
FkResult SolveFk(const WristModel& m, const Vec3& theta, const Mat3* R_guess = nullptr);

/// The pose part of SolveFk alone, warm-started from a unit quaternion: R_sp, q_sp, jacobian,
/// residual, iterations and status as SolveFk gives them; `deflection` and `duct_angle` are NOT
/// filled (FkDeflection / FkDuctAngle give them when needed). For a simulator's step loop.
FkResult SolveFkPose(const WristModel& m, const Vec3& theta, const Quat& q_guess);
/// The same with the proximal-axis trigonometry supplied: cos_theta[i], sin_theta[i] are cos θ_i,
/// sin θ_i to rounding (a step loop that carries them saves three sincos per step). The cold-start
/// and continuation fallbacks still work from theta.
FkResult SolveFkPose(const WristModel& m, const Vec3& theta, const Vec3& cos_theta, const Vec3& sin_theta,
                     const Quat& q_guess);

/// The thrust axis t_b (body axes) of a platform orientation R_sp.
Vec3 FkThrustAxisBody(const Mat3& R_sp);

/// Thrust-axis deflections of a platform orientation (what SolveFk reports).
Deflection FkDeflection(const Mat3& R_sp);

/// The multi-turn duct angle of a closed pose (θ, R_sp), as SolveFk reports it.
double FkDuctAngle(const WristModel& m, const Vec3& theta, const Mat3& R_sp);

/// The FK working-mode test (math.md §3.7): signs of every B_ii and of det A equal those at home and
/// the tilt is at most tilt_reach_max() (+1°). Does not check the closure residual.
bool IsWorkingMode(const WristModel& m, const Vec3& theta, const Mat3& R_sp);

/// Closure residuals g_i = w_i(θ_i)·R_sp v_i⁰ − cos α2 (math.md §3.1).
Vec3 ClosureResidual(const WristModel& m, const Vec3& theta, const Mat3& R_sp);

std::string_view ToString(FkStatus s);  ///< "ok", "recovered", "not_converged"

// ---- differential kinematics and statics (math.md §3.5, §3.6) --------------------------------

/// J_thetadot_omega = B⁻¹ A: joint rates for a platform angular velocity ω (in {s}, relative to
/// the hull). Precondition: not at a serial singularity (B_ii ≠ 0).
Mat3 CalcJacobian(const WristModel& m, const Vec3& theta, const Mat3& R_sp);

/// Joint torques τ = J⁻ᵀ m_s that deliver the platform moment m_s (in {s}) with massless legs.
Vec3 CalcJointTorques(const WristModel& m, const Vec3& theta, const Mat3& R_sp, const Vec3& m_s);

struct SingularityMeasures {
  double serial{0.0};    ///< z1 = min_i |B_ii| / sin α1 (0 at the workspace boundary)
  double parallel{0.0};  ///< z2 = |det[â1 â2 â3]| (0 at a parallel singularity)
  double inv_cond{0.0};  ///< 1/κ₂(J)
};
SingularityMeasures CalcSingularity(const WristModel& m, const Vec3& theta, const Mat3& R_sp);

/// True when every leg can reach R_sp (|C_i| ≤ ρ_i, ρ_i > 0).
bool IsReachable(const WristModel& m, const Mat3& R_sp);

/// Leg vectors (math.md §3.1), exposed for tests and diagnostics.
Vec3 ProximalAxis(const WristModel& m, double theta);             ///< w_i(θ) in {s}
Vec3 DistalAxis(const WristModel& m, int leg, const Mat3& R_sp);  ///< v_i = R_sp v_i⁰ in {s}, leg 0..2

}  // namespace swan

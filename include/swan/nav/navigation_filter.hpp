#pragma once
/// The navigation filter (docs/navigation.md): raw AHRS, gyro, DVL, depth and acoustic-fix samples
/// in, the NavigationState every controller consumes out. A cascade of two extended Kalman filters
/// with fixed-size matrices:
///   - attitude: 6 states (heading, pitch, roll, gyro bias p, q, r), propagated with the gyro and
///     corrected by the AHRS angles;
///   - translation: 9 states (p_0G world, water velocity v_w body, current c world), propagated
///     with the vehicle's water-velocity model driven by the commanded thrust, corrected by DVL
///     (v_w + R_0bᵀ c), depth (−Y0) and position fixes (p_0G).
/// Late fixes are fused at the time they describe by rewinding a fixed-capacity ring buffer of past
/// translational states and re-propagating. Update never allocates and never throws.
///
/// Usage:  NavigationFilter nav(params, spec, model);
///         for each 100 Hz tick:  const NavigationState& s = nav.Update(samples, {thrust_force_b});
#include <cstdint>
#include <vector>

#include "swan/common/signals.hpp"
#include "swan/common/types.hpp"
#include "swan/nav/nav_params.hpp"

namespace swan {

using NavVec9 = Eigen::Matrix<double, 9, 1>;
using NavMat9 = Eigen::Matrix<double, 9, 9>;

/// The last normalised innovation squared of each measurement type (computed before the gate, so
/// a rejected sample shows its NIS too) and how many were computed.
struct NavNis {
  double ahrs{0.0};   ///< 3 dof (heading, pitch, roll)
  double dvl{0.0};    ///< 3 dof
  double depth{0.0};  ///< 1 dof
  double fix{0.0};    ///< 3 dof, evaluated at the time the fix describes
  long ahrs_count{0}, dvl_count{0}, depth_count{0}, fix_count{0};
};

/// Bookkeeping of the aids, for telemetry and tests.
struct NavCounters {
  long dvl_accepted{0}, dvl_rejected{0}, dvl_forced{0};
  long depth_accepted{0}, depth_rejected{0}, depth_forced{0};
  long fix_accepted{0}, fix_rejected{0}, fix_forced{0};
  long fix_dropped{0};   ///< fixes older than the replay buffer (or describing a time before the start)
  long replays{0};       ///< fixes fused in the past (latency > 0)
  long replay_steps{0};  ///< steps re-propagated by those replays
};

class NavigationFilter {
 public:
  /// Validates everything (throws ConfigError for bad params, std::invalid_argument for a bad
  /// spec or model) and allocates the replay buffer. The filter then waits for its first AHRS
  /// sample (attitude) and first fix (position), see Update.
  NavigationFilter(const NavParams& params, const NavSensorSpec& spec = {}, const NavVehicleModel& model = {});

  /// Predicts to s.t and fuses every fresh sample of the delivery: AHRS (attitude) first, then DVL,
  /// depth, and a fix at the time it describes (replaying the buffer when that is in the past).
  /// `u` is the thrust that acted over the interval that ends at s.t. The gyro of a delivery is
  /// the mean body rate over that interval; without a fresh AHRS sample the last gyro is held.
  /// Before initialisation the filter starts itself: attitude from the first AHRS sample, the
  /// translational states from the first fix (depth and DVL if already seen). Never allocates.
  const NavigationState& Update(const NavSamples& s, const NavInput& u);

  /// Starts from a guess at time t: p_0G, v_water_b, heading/pitch/roll, current_0 and their
  /// 1-sigmas guess.sigma_p, sigma_v (used for v_water_b), sigma_attitude, sigma_current; a sigma
  /// ≤ 0 takes the params' initial value. The gyro bias starts at `gyro_bias` with the params'
  /// initial sigma. Clears the replay buffer and the health history.
  void Reset(const NavigationState& guess, double t, const Vec3& gyro_bias = Vec3::Zero());

  const NavigationState& state() const { return out_; }
  bool initialised() const { return att_init_ && trans_init_; }
  double time() const { return t_; }
  /// Attitude filter: (heading, pitch, roll, bias p, q, r) and its covariance [rad, rad/s].
  const Vec6& attitude_state() const { return xa_; }
  const Mat6& attitude_covariance() const { return Pa_; }
  /// Translational filter: (p_0G, v_w body, c world) and its covariance [m, m/s].
  const NavVec9& translational_state() const { return xt_; }
  const NavMat9& translational_covariance() const { return Pt_; }
  Vec3 gyro_bias() const { return xa_.tail<3>(); }
  const NavNis& last_nis() const { return nis_; }
  const NavCounters& counters() const { return counters_; }
  /// Gate thresholds on the NIS for 1 and 3 degrees of freedom.
  double gate1() const { return gate1_; }
  double gate3() const { return gate3_; }
  /// Steps the replay buffer holds.
  int buffer_capacity() const { return static_cast<int>(ring_.size()); }

 private:
  /// One step of the translational filter, kept for replay: what drove it and its posterior.
  struct Step {
    double t{0.0};  // end of the step [s]
    double dt{0.0};
    Mat3 R_post{Mat3::Identity()};  // R_0b estimate at t (after the AHRS update)
    Vec3 w{Vec3::Zero()};           // body rate over the step (gyro − bias)
    Vec3 force{Vec3::Zero()};       // thrust over the step
    bool dvl{false}, dvl_forced{false}, depth{false}, depth_forced{false}, fix{false}, fix_forced{false};
    Vec3 dvl_v{Vec3::Zero()};
    double depth_z{0.0};
    double fix_t{0.0};
    Vec3 fix_p{Vec3::Zero()};
    NavVec9 x{NavVec9::Zero()};  // posterior at t, every aid of this step included
    NavMat9 P{NavMat9::Zero()};
  };

  void InitAttitude(const AhrsSample& a);
  bool TryInitTranslation(const NavSamples& s);
  void PredictAttitude(double dt, const Vec3& w);
  void UpdateAhrs(const AhrsSample& a);
  void CacheAttitude();
  void PredictTranslation(NavVec9& x, NavMat9& P, const Mat3& R, const Vec3& w, const Vec3& force, double dt) const;
  /// Squared process-noise density of the water velocity at this estimated speed over ground.
  double AccelNoiseDensitySquared(double ground_speed) const;
  // Measurement updates: return true when accepted; `force` fuses whatever the gate says (after
  // inflating the covariance so the sample is consistent); `gate` false skips the gate (replay).
  enum class Gate { kTest, kForce, kNone };
  bool UpdateDvl(NavVec9& x, NavMat9& P, const Mat3& R, const Vec3& z, Gate g, double* nis) const;
  bool UpdateDepth(NavVec9& x, NavMat9& P, double z, Gate g, double* nis) const;
  bool UpdateFix(NavVec9& x, NavMat9& P, const Vec3& z, Gate g, double* nis) const;
  /// What the gate made of one sample: fused (`ok`), fused by the rule against lock-out (`forced`)
  /// and its NIS before the gate.
  struct GateOutcome {
    bool ok{false};
    bool forced{false};
    double nis{0.0};
  };
  /// The gate and the rule against lock-out (docs/navigation.md §4) for one aid: `update(gate,
  /// nis)` through the gate and, when it fails after max_rejections consecutive failures, forced
  /// in. Keeps the aid's run of rejections in `reject_run`.
  template <class Fuse>
  GateOutcome GateOrForce(Fuse&& update, int& reject_run) const;
  void ProcessDvl(const DvlSample& d, Step& rec);
  void ProcessDepth(const DepthSample& d, Step& rec);
  void ProcessFix(const FixSample& f, double now);
  void Replay(int from_age);  // re-propagates the steps newer than the one `from_age` back
  Step& StepAt(int age) { return ring_[static_cast<std::size_t>((head_ - age + cap_) % cap_)]; }
  void PushStep();
  void Output(double t);

  NavParams params_;
  NavSensorSpec spec_;
  NavVehicleModel model_;
  Vec3 mass_total_, mass_inv_;
  double q_accel_, q_current_, q_bias_, gyro_var_;
  Vec3 r_ahrs_;
  double gate1_, gate3_;

  // Attitude filter.
  Vec6 xa_{Vec6::Zero()};
  Mat6 Pa_{Mat6::Zero()};
  bool att_init_{false};
  Vec3 gyro_{Vec3::Zero()};
  double sh_{0.0}, ch_{1.0}, sp_{0.0}, cp_{1.0}, sr_{0.0}, cr_{1.0};
  Mat3 R_{Mat3::Identity()};

  // Translational filter.
  NavVec9 xt_{NavVec9::Zero()};
  NavMat9 Pt_{NavMat9::Zero()};
  bool trans_init_{false};
  bool have_depth_{false}, have_dvl_{false};
  double last_depth_{0.0};
  Vec3 last_dvl_{Vec3::Zero()};

  // Replay buffer.
  std::vector<Step> ring_;
  int cap_{0}, head_{-1}, count_{0};

  // Health.
  double t_{0.0};
  bool started_{false};
  double t_ahrs_{0.0}, t_dvl_{0.0}, t_depth_{0.0}, t_fix_{0.0};
  int dvl_reject_run_{0}, depth_reject_run_{0}, fix_reject_run_{0};
  bool dvl_rejected_{false}, fix_rejected_{false};

  NavNis nis_;
  NavCounters counters_;
  NavigationState out_;
};

}  // namespace swan

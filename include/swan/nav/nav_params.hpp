#pragma once
/// What the navigation filter (swan::nav, docs/navigation.md) is told about the world it runs in:
/// the tuning it reads from the scenario (YAML block `navigation`), the noise figures of the sensors
/// it fuses, and the vehicle's water-velocity model. Vehicle side: includes swan/common only.
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// YAML block `navigation`: the filter's tuning. Sensor noise is not here (NavSensorSpec, filled by
/// the simulator from the same figures that corrupt the data); these are the model-mismatch
/// densities, the gate, the health rules and the initial uncertainty.
struct NavParams {
  double model_accel_noise{0.02};           ///< white acceleration density on each water-velocity axis [m/s²/√Hz]
  double model_accel_noise_at_rest{0.002};  ///< the same at rest over ground; 0 = off [m/s²/√Hz]
  double rest_speed{0.4};                   ///< speed over ground from which model_accel_noise applies in full [m/s]
  double current_walk{0.002};               ///< random walk of each current component [m/s/√s]
  double gyro_bias_walk_deg_s{0.0};    ///< extra gyro-bias random walk, added in quadrature to the spec's [deg/s/√s]
  double gate_probability{0.999};      ///< chi-square probability of the innovation gate
  int max_rejections{5};               ///< consecutive rejections after which an aid is forced in
  double stale_time{2.5};              ///< time without an accepted sample before the stale bit [s]
  double initial_position_sigma{5.0};  ///< 1-sigma of each coordinate when a guess has none [m]
  double initial_velocity_sigma{0.5};  ///< 1-sigma of each water-velocity component [m/s]
  double initial_heading_sigma{0.35};  ///< 1-sigma of heading when a guess has none [rad]
  double initial_tilt_sigma{0.05};     ///< 1-sigma of pitch and roll when a guess has none [rad]
  double initial_gyro_bias_sigma_deg_s{0.05};  ///< 1-sigma of each gyro bias at start [deg/s]
  double initial_current_sigma{0.3};           ///< 1-sigma of each current component [m/s]
  double max_fix_latency{1.0};                 ///< oldest fix (delivery time − described time) kept for replay [s]
  Vec3 initial_position_error{Vec3::Zero()};   ///< error of the launch position the filter starts from [m]
  double initial_heading_error{0.0};           ///< error of the launch heading the filter starts from [rad]

  template <class V>
  void Visit(V& v) {
    v.Field(
        "model_accel_noise", model_accel_noise,
        {.unit = "m/s^2/sqrt(Hz)",
         .bounds = {0.0, 10.0, true, false},
         .doc = "white acceleration density on each axis of the water-velocity model (model mismatch)",
         .source = "docs/navigation.md",
         .range_source =
             "the filter's process noise must be positive for its covariance to stay positive definite; 10 m/s² per "
             "square-root Hz is an unmodelled acceleration of 1 g within a 1 Hz band, far beyond this vehicle"});
    v.Field("model_accel_noise_at_rest", model_accel_noise_at_rest,
            {.unit = "m/s^2/sqrt(Hz)",
             .bounds = {0.0, 10.0},
             .doc = "the same density at rest over ground, blended into model_accel_noise as the estimated speed "
                    "over ground rises to rest_speed (weight (speed/rest_speed)^2); 0 keeps model_accel_noise at "
                    "every speed",
             .source = "docs/navigation.md",
             .range_source = "as model_accel_noise; 0 is the switch that turns the blend off"});
    v.Field("rest_speed", rest_speed,
            {.unit = "m/s",
             .bounds = {0.0, 10.0, true, false},
             .doc = "estimated speed over ground from which model_accel_noise applies in full (used only with "
                    "model_accel_noise_at_rest > 0)",
             .source = "docs/navigation.md",
             .range_source = "positive, to divide by; 10 m/s is beyond any AUV"});
    v.Field("current_walk", current_walk,
            {.unit = "m/s/sqrt(s)",
             .bounds = {0.0, 1.0, true, false},
             .doc = "random-walk density of each world component of the water current",
             .source = "docs/navigation.md",
             .range_source = "positive, for the covariance to stay positive definite; 1 m/s per square-root second "
                             "would change the current by its largest value (10 m/s) in 100 s"});
    v.Field("gyro_bias_walk_deg_s", gyro_bias_walk_deg_s,
            {.unit = "deg/s/sqrt(s)",
             .bounds = {0.0, 10.0},
             .doc = "extra gyro-bias random walk, added in quadrature to the sensor's own figure",
             .source = "docs/navigation.md",
             .range_source = "bias random walks of MEMS gyros are well below 0.1 °/s per square-root second; 10 is "
                             "over 100 times that"});
    v.Field("gate_probability", gate_probability,
            {.bounds = {0.5, 1.0, false, true},
             .doc = "chi-square probability of the innovation (NIS) gate for fixes, DVL and depth",
             .source = "docs/navigation.md",
             .range_source = "a chi-square probability: below 0.5 the gate rejects half of the good samples, and at 1 "
                             "its threshold is infinite"});
    v.Field(
        "max_rejections", max_rejections,
        {.bounds = {1.0, 1000.0},
         .doc = "consecutive gate rejections of one aid after which its covariance is inflated and the sample fused",
         .source = "docs/navigation.md",
         .range_source = "at least one; 1000 rejections in a row is 10 s of a 100 Hz aid"});
    v.Field(
        "stale_time", stale_time,
        {.unit = "s",
         .bounds = {0.0, 3600.0, true, false},
         .doc = "time without an accepted sample of an aid before its stale health bit is set",
         .source = "docs/navigation.md",
         .range_source = "an hour without an accepted sample; positive, since 0 would call every aid stale at once"});
    v.Field("initial_position_sigma", initial_position_sigma,
            {.unit = "m",
             .bounds = {0.0, 1.0e5, true, false},
             .doc = "initial 1-sigma of each position coordinate when the guess gives none",
             .source = "docs/navigation.md",
             .range_source = "the workspace (1e5 m); positive, for the covariance to be positive definite"});
    v.Field("initial_velocity_sigma", initial_velocity_sigma,
            {.unit = "m/s",
             .bounds = {0.0, 100.0, true, false},
             .doc = "initial 1-sigma of each water-velocity component",
             .source = "docs/navigation.md",
             .range_source = "twice the speed range (50 m/s); positive, for the covariance to be positive definite"});
    v.Angle("initial_heading_sigma_deg", initial_heading_sigma,
            {.unit = "deg",
             .bounds = {0.0, 180.0, true, false},
             .doc = "initial 1-sigma of the heading when the guess gives none",
             .source = "docs/navigation.md",
             .range_source = "half a turn; positive, for the covariance to be positive definite"});
    v.Angle("initial_tilt_sigma_deg", initial_tilt_sigma,
            {.unit = "deg",
             .bounds = {0.0, 90.0, true, false},
             .doc = "initial 1-sigma of pitch and roll when the guess gives none",
             .source = "docs/navigation.md",
             .range_source =
                 "a quarter turn, the whole range of pitch; positive, for the covariance to be positive definite"});
    v.Field(
        "initial_gyro_bias_sigma_deg_s", initial_gyro_bias_sigma_deg_s,
        {.unit = "deg/s",
         .bounds = {0.0, 100.0, true, false},
         .doc = "initial 1-sigma of each gyro bias",
         .source = "docs/navigation.md",
         .range_source = "a tenth of a MEMS gyro's full scale; positive, for the covariance to be positive definite"});
    v.Field("initial_current_sigma", initial_current_sigma,
            {.unit = "m/s",
             .bounds = {0.0, 10.0, true, false},
             .doc = "initial 1-sigma of each world component of the water current",
             .source = "docs/navigation.md",
             .range_source = "the largest current (10 m/s); positive, for the covariance to be positive definite"});
    v.Field("initial_position_error", initial_position_error,
            {.unit = "m",
             .bounds = {-1.0e4, 1.0e4},
             .doc = "error of the launch position the filter is started from (world axes), to study convergence; the "
                    "simulator starts the filter at the true launch state plus this error",
             .source = "docs/navigation.md",
             .range_source = "a launch position wrong by 10 km, a tenth of the workspace"});
    v.Angle("initial_heading_error_deg", initial_heading_error,
            {.unit = "deg",
             .bounds = {-180.0, 180.0},
             .doc = "error of the launch heading the filter is started from",
             .source = "docs/navigation.md",
             .range_source = "half a turn either way covers every heading error"});
    v.Field("max_fix_latency", max_fix_latency,
            {.unit = "s",
             .bounds = {0.0, 10.0},
             .doc = "largest fix latency (delivery minus described time) buffered for replay; older fixes are dropped",
             .source = "docs/navigation.md",
             .range_source =
                 "as a sensor's latency: the delays of acoustic fixes are below about 1 s, 10 s is ten times that"});
  }
};

/// Appends a violation for every value of `p` outside its declared bounds or not finite (keys
/// `navigation.*`).
void CheckNavParams(const NavParams& p, std::vector<Violation>& out);

/// The noise of the sensors the filter fuses, as the filter assumes it (1-sigma, SI). The simulator
/// fills it from the figures it corrupts the samples with. Defaults: a navigation-grade MEMS AHRS,
/// a 5 mm/s DVL, a 2 cm depth cell and a 0.1 m acoustic fix.
struct NavSensorSpec {
  double heading_sigma{0.5 * kPi / 180.0};     ///< AHRS heading white noise per sample [rad]
  double pitch_sigma{0.1 * kPi / 180.0};       ///< AHRS pitch [rad]
  double roll_sigma{0.1 * kPi / 180.0};        ///< AHRS roll [rad]
  double gyro_sigma{0.01 * kPi / 180.0};       ///< gyro white noise per sample, each axis [rad/s]
  double gyro_bias_walk{0.001 * kPi / 180.0};  ///< gyro bias random walk [rad/s/√s]
  double ahrs_rate{100.0};                     ///< AHRS (and filter update) rate [Hz]
  double dvl_sigma{0.005};                     ///< DVL bottom-track noise per component [m/s]
  double depth_sigma{0.02};                    ///< depth noise [m]
  double fix_sigma{0.1};                       ///< acoustic fix noise per world coordinate [m]
  double fix_latency_max{0.5};                 ///< largest latency of a fix to buffer for [s]
};

/// The water-velocity model: per body axis i, (m + a_i) dv_i/dt = F_i − d_i v_i |v_i|, plus the
/// rigid-body coupling −w_b × ((m + a) ∘ v). Defaults: the real vehicle.
struct NavVehicleModel {
  double mass{80.0};                 ///< [kg]
  Vec3 added_mass{5.3, 70.7, 70.7};  ///< surge, heave (body y), sway (body z) added mass [kg]
  Vec3 drag{25.0, 125.0, 125.0};     ///< quadratic drag coefficients [kg/m]
};

/// The p-quantile of the chi-square distribution with `dof` degrees of freedom, by bisection on the
/// regularised lower incomplete gamma function P(dof/2, x/2) (series / continued fraction), to a
/// relative 1e-12. p in (0, 1), dof ≥ 1; throws std::invalid_argument otherwise. Not for the loop.
double ChiSquareQuantile(double p, int dof);

}  // namespace swan

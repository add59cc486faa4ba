#pragma once
/// Parameters of the sensor suite (YAML block `sensors`, docs/sensors.md): the figures of the AHRS
/// with its gyros, the DVL, the depth sensor, the acoustic position fixes and the drives'
/// encoders, the named profiles, and the noise the navigation filter is told. The suite itself is
/// in swan/sim/sensors.hpp.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/signals.hpp"
#include "swan/common/types.hpp"
#include "swan/nav/nav_params.hpp"

namespace swan {

/// Named sets of sensor figures (docs/sensors.md, "Profiles").
enum class SensorProfile {
  kIdeal,    ///< no sensor model: the controller sees the true state (the paper's assumption)
  kExact,    ///< every sensor at its rate and latency-free, with no error: the filter's own lag
  kMemsNav,  ///< navigation-grade MEMS AHRS, DVL, pressure sensor, USBL fixes
};
inline constexpr std::array<EnumName<SensorProfile>, 3> kSensorProfileNames{
    {{SensorProfile::kIdeal, "ideal"}, {SensorProfile::kExact, "exact"}, {SensorProfile::kMemsNav, "mems_nav"}}};

/// Attitude and heading reference with its rate gyros (YAML `sensors.ahrs`). Angles in radians
/// inside (degrees in the file); the gyro figures are kept in deg/s as written.
struct AhrsParams {
  double rate{100.0};                  ///< samples per second [Hz]
  double latency{0.0};                 ///< delay from measurement to delivery [s]
  double dropout{0.0};                 ///< probability that a sample is lost [-]
  double heading_noise{0.0};           ///< 1-sigma white noise on φ per sample [rad]
  double pitch_noise{0.0};             ///< on ψ [rad]
  double roll_noise{0.0};              ///< on ϑ [rad]
  double heading_bias{0.0};            ///< constant bias of φ [rad]
  double pitch_bias{0.0};              ///< [rad]
  double roll_bias{0.0};               ///< [rad]
  double heading_bias_walk{0.0};       ///< random walk of the heading bias [rad/√s]
  double resolution{0.0};              ///< quantisation step of the three angles [rad] (0 = none)
  double gyro_noise_deg_s{0.0};        ///< 1-sigma white noise on each body rate per sample [deg/s]
  Vec3 gyro_bias_deg_s{Vec3::Zero()};  ///< constant gyro bias (p, q, r) at the start [deg/s]
  double gyro_bias_walk_deg_s{0.0};    ///< gyro bias random walk [deg/s/√s]

  template <class V>
  void Visit(V& v) {
    v.Field("rate", rate,
            {.unit = "Hz",
             .bounds = {0.0, 1e4, true, false},
             .doc = "AHRS samples per second; at most the vehicle rate, which it must divide",
             .source = "docs/sensors.md",
             .range_source = "underwater navigation sensors deliver at most a few hundred samples a second; 10 kHz is "
                             "far beyond, and the model check also demands at most the vehicle rate; positive because "
                             "the sample period divides by it"});
    v.Field("latency", latency,
            {.unit = "s",
             .bounds = {0.0, 10.0},
             .doc = "delay from measurement to delivery; a whole number of vehicle periods",
             .source = "docs/sensors.md",
             .range_source = "the acoustic and processing delays of underwater sensors are below about 1 s (a USBL fix "
                             "from 1.5 km takes about 1 s of travel time); 10 s is ten times that"});
    v.Field("dropout", dropout,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a sample is lost",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that no sample ever arrives"});
    v.Angle("heading_noise_deg", heading_noise,
            {.unit = "deg",
             .bounds = {0.0, 90.0},
             .doc = "1-sigma white noise on the measured heading, per sample",
             .source = "docs/sensors.md",
             .range_source = "a 1-sigma noise of 90° already makes the angle meaningless; MEMS AHRS are 0.1 to 2°"});
    v.Angle("pitch_noise_deg", pitch_noise,
            {.unit = "deg",
             .bounds = {0.0, 90.0},
             .doc = "1-sigma white noise on the measured pitch, per sample",
             .source = "docs/sensors.md",
             .range_source = "a 1-sigma noise of 90° already makes the angle meaningless; MEMS AHRS are 0.1 to 2°"});
    v.Angle("roll_noise_deg", roll_noise,
            {.unit = "deg",
             .bounds = {0.0, 90.0},
             .doc = "1-sigma white noise on the measured roll, per sample",
             .source = "docs/sensors.md",
             .range_source = "a 1-sigma noise of 90° already makes the angle meaningless; MEMS AHRS are 0.1 to 2°"});
    v.Angle("heading_bias_deg", heading_bias,
            {.unit = "deg",
             .bounds = {-180.0, 180.0},
             .doc = "constant bias of the measured heading (magnetic deviation)",
             .source = "docs/sensors.md",
             .range_source = "an angle offset, at most half a turn either way"});
    v.Angle("pitch_bias_deg", pitch_bias,
            {.unit = "deg",
             .bounds = {-90.0, 90.0},
             .doc = "constant bias of the measured pitch",
             .source = "docs/sensors.md",
             .range_source = "a pitch lies within ±90°"});
    v.Angle("roll_bias_deg", roll_bias,
            {.unit = "deg",
             .bounds = {-180.0, 180.0},
             .doc = "constant bias of the measured roll",
             .source = "docs/sensors.md",
             .range_source = "an angle offset, at most half a turn either way"});
    v.Angle("heading_bias_walk_deg", heading_bias_walk,
            {.unit = "deg/sqrt(s)",
             .bounds = {0.0, 10.0},
             .doc = "random walk of the heading bias (its standard deviation grows by this per square-root second)",
             .source = "docs/sensors.md",
             .range_source = "bias random walks of MEMS gyros and magnetometers are well below 0.1 per square-root "
                             "second (in these units); 10 is over 100 times that"});
    v.Angle("resolution_deg", resolution,
            {.unit = "deg",
             .bounds = {0.0, 10.0},
             .doc = "quantisation step of the three measured angles (0 = none)",
             .source = "docs/sensors.md",
             .range_source = "a quantisation step: digital AHRS output 0.01 to 0.1°, so 10° is far coarser than any"});
    v.Field("gyro_noise_deg_s", gyro_noise_deg_s,
            {.unit = "deg/s",
             .bounds = {0.0, 1000.0},
             .doc = "1-sigma white noise on each measured body rate, per sample",
             .source = "docs/sensors.md",
             .range_source =
                 "the full scale of a typical MEMS gyro (±1000 to 2000 °/s); real per-sample noise is below 1 °/s"});
    v.Field("gyro_bias_deg_s", gyro_bias_deg_s,
            {.unit = "deg/s",
             .bounds = {-1000.0, 1000.0},
             .doc = "gyro bias of (p, q, r) at the start of the run",
             .source = "docs/sensors.md",
             .range_source = "at most the full scale of a typical MEMS gyro (±1000 to 2000 °/s)"});
    v.Field("gyro_bias_walk_deg_s", gyro_bias_walk_deg_s,
            {.unit = "deg/s/sqrt(s)",
             .bounds = {0.0, 10.0},
             .doc = "random walk of each gyro bias (bias instability)",
             .source = "docs/sensors.md",
             .range_source = "bias random walks of MEMS gyros and magnetometers are well below 0.1 per square-root "
                             "second (in these units); 10 is over 100 times that"});
  }
};

/// Doppler velocity log, bottom track: velocity over ground in body axes (YAML `sensors.dvl`).
struct DvlParams {
  double rate{5.0};             ///< [Hz]
  double latency{0.0};          ///< [s]
  double dropout{0.0};          ///< [-]
  double noise_mps{0.0};        ///< 1-sigma white noise on each component [m/s]
  Vec3 bias_mps{Vec3::Zero()};  ///< constant bias (u, v, w) [m/s]
  double bias_walk_mps{0.0};    ///< random walk of each bias component [m/s/√s]
  double resolution_mps{0.0};   ///< quantisation step [m/s]
  double outlier{0.0};          ///< probability that a sample is an outlier [-]
  double outlier_mps{0.0};      ///< size of an outlier (a random direction) [m/s]

  template <class V>
  void Visit(V& v) {
    v.Field("rate", rate,
            {.unit = "Hz",
             .bounds = {0.0, 1e4, true, false},
             .doc = "DVL samples per second; at most the vehicle rate, which it must divide",
             .source = "docs/sensors.md",
             .range_source = "underwater navigation sensors deliver at most a few hundred samples a second; 10 kHz is "
                             "far beyond, and the model check also demands at most the vehicle rate; positive because "
                             "the sample period divides by it"});
    v.Field("latency", latency,
            {.unit = "s",
             .bounds = {0.0, 10.0},
             .doc = "delay from measurement to delivery; a whole number of vehicle periods",
             .source = "docs/sensors.md",
             .range_source = "the acoustic and processing delays of underwater sensors are below about 1 s (a USBL fix "
                             "from 1.5 km takes about 1 s of travel time); 10 s is ten times that"});
    v.Field("dropout", dropout,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a sample is lost (no bottom lock)",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that no sample ever arrives"});
    v.Field("noise_mps", noise_mps,
            {.unit = "m/s",
             .bounds = {0.0, 10.0},
             .doc = "1-sigma white noise on each velocity component, per sample",
             .source = "docs/sensors.md",
             .range_source = "DVL noise is a few mm/s to cm/s; 10 m/s, the largest current, is beyond any"});
    v.Field(
        "bias_mps", bias_mps,
        {.unit = "m/s",
         .bounds = {-10.0, 10.0},
         .doc = "constant bias of (u, v, w)",
         .source = "docs/sensors.md",
         .range_source = "at most the largest current (10 m/s); DVL biases are fractions of a percent of the speed"});
    v.Field("bias_walk_mps", bias_walk_mps,
            {.unit = "m/s/sqrt(s)",
             .bounds = {0.0, 1.0},
             .doc = "random walk of each bias component",
             .source = "docs/sensors.md",
             .range_source =
                 "DVL biases drift by far less than 1 cm/s a second; 1 m/s per square-root second is beyond any"});
    v.Field("resolution_mps", resolution_mps,
            {.unit = "m/s",
             .bounds = {0.0, 1.0},
             .doc = "quantisation step of each component (0 = none)",
             .source = "docs/sensors.md",
             .range_source = "DVLs output mm/s; a step of 1 m/s is coarser than any"});
    v.Field("outlier", outlier,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a sample is an outlier",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that every sample is wrong"});
    v.Field("outlier_mps", outlier_mps,
            {.unit = "m/s",
             .bounds = {0.0, 100.0},
             .doc = "size of an outlier, added in a random direction",
             .source = "docs/sensors.md",
             .range_source =
                 "twice the speed range (50 m/s): an outlier larger than any speed the vehicle or the water can have"});
  }
};

/// Pressure (depth) sensor (YAML `sensors.depth`).
struct DepthParams {
  double rate{10.0};         ///< [Hz]
  double latency{0.0};       ///< [s]
  double dropout{0.0};       ///< [-]
  double noise_m{0.0};       ///< 1-sigma white noise [m]
  double bias_m{0.0};        ///< constant bias [m]
  double bias_walk_m{0.0};   ///< random walk of the bias [m/√s]
  double resolution_m{0.0};  ///< quantisation step [m]
  double outlier{0.0};       ///< [-]
  double outlier_m{0.0};     ///< size of an outlier (random sign) [m]

  template <class V>
  void Visit(V& v) {
    v.Field("rate", rate,
            {.unit = "Hz",
             .bounds = {0.0, 1e4, true, false},
             .doc = "depth samples per second; at most the vehicle rate, which it must divide",
             .source = "docs/sensors.md",
             .range_source = "underwater navigation sensors deliver at most a few hundred samples a second; 10 kHz is "
                             "far beyond, and the model check also demands at most the vehicle rate; positive because "
                             "the sample period divides by it"});
    v.Field("latency", latency,
            {.unit = "s",
             .bounds = {0.0, 10.0},
             .doc = "delay from measurement to delivery; a whole number of vehicle periods",
             .source = "docs/sensors.md",
             .range_source = "the acoustic and processing delays of underwater sensors are below about 1 s (a USBL fix "
                             "from 1.5 km takes about 1 s of travel time); 10 s is ten times that"});
    v.Field("dropout", dropout,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a sample is lost",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that no sample ever arrives"});
    v.Field("noise_m", noise_m,
            {.unit = "m",
             .bounds = {0.0, 100.0},
             .doc = "1-sigma white noise on the depth, per sample",
             .source = "docs/sensors.md",
             .range_source = "pressure depth sensors resolve centimetres; 100 m of noise is beyond any"});
    v.Field("bias_m", bias_m,
            {.unit = "m",
             .bounds = {-100.0, 100.0},
             .doc = "constant bias of the depth (surface pressure offset)",
             .source = "docs/sensors.md",
             .range_source = "an offset of 10 bar (1 bar is about 10 m of water), far beyond a surface-pressure or "
                             "water-density error (0.1 to 1 m)"});
    v.Field("bias_walk_m", bias_walk_m,
            {.unit = "m/sqrt(s)",
             .bounds = {0.0, 10.0},
             .doc = "random walk of the depth bias",
             .source = "docs/sensors.md",
             .range_source = "depth-sensor drift is millimetres an hour; 10 m per square-root second is beyond any"});
    v.Field("resolution_m", resolution_m,
            {.unit = "m",
             .bounds = {0.0, 10.0},
             .doc = "quantisation step of the depth (0 = none)",
             .source = "docs/sensors.md",
             .range_source = "a quantisation step of 10 m is coarser than any depth sensor (mm to cm)"});
    v.Field("outlier", outlier,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a sample is an outlier",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that every sample is wrong"});
    v.Field("outlier_m", outlier_m,
            {.unit = "m",
             .bounds = {0.0, 1000.0},
             .doc = "size of an outlier (random sign)",
             .source = "docs/sensors.md",
             .range_source = "a sixth of the depth rating of the deepest AUVs (6000 m): larger than any plausible "
                             "glitch of a pressure sensor"});
  }
};

/// Acoustic position fixes of the USBL/LBL kind (YAML `sensors.fix`).
struct FixParams {
  double rate{1.0};       ///< [Hz]
  double latency{0.0};    ///< the fix describes the position this long before it arrives [s]
  double dropout{0.0};    ///< [-]
  double noise_m{0.0};    ///< 1-sigma white noise on each world coordinate [m]
  double outlier{0.0};    ///< [-]
  double outlier_m{0.0};  ///< size of an outlier (a random direction) [m]

  template <class V>
  void Visit(V& v) {
    v.Field("rate", rate,
            {.unit = "Hz",
             .bounds = {0.0, 1e4, true, false},
             .doc = "position fixes per second; at most the vehicle rate, which it must divide",
             .source = "docs/sensors.md",
             .range_source = "underwater navigation sensors deliver at most a few hundred samples a second; 10 kHz is "
                             "far beyond, and the model check also demands at most the vehicle rate; positive because "
                             "the sample period divides by it"});
    v.Field("latency", latency,
            {.unit = "s",
             .bounds = {0.0, 10.0},
             .doc = "the fix describes the position this long before it arrives (acoustic travel and processing); a "
                    "whole number of vehicle periods",
             .source = "docs/sensors.md",
             .range_source = "the acoustic and processing delays of underwater sensors are below about 1 s (a USBL fix "
                             "from 1.5 km takes about 1 s of travel time); 10 s is ten times that"});
    v.Field("dropout", dropout,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a fix is lost",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that no sample ever arrives"});
    v.Field("noise_m", noise_m,
            {.unit = "m",
             .bounds = {0.0, 1000.0},
             .doc = "1-sigma white noise on each world coordinate of the fix",
             .source = "docs/sensors.md",
             .range_source = "USBL and GNSS fixes are good to 0.1 to 10 m; 1000 m is a hundred times the worst"});
    v.Field("outlier", outlier,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "probability that a fix is an outlier (multipath)",
             .source = "docs/sensors.md",
             .range_source = "a probability; 1 would mean that every sample is wrong"});
    v.Field("outlier_m", outlier_m,
            {.unit = "m",
             .bounds = {0.0, 1e4},
             .doc = "size of an outlier, added in a random direction",
             .source = "docs/sensors.md",
             .range_source = "10 km, a tenth of the workspace: farther than any multipath or false lock"});
  }
};

/// The drives' encoders, sampled at the servo rate (YAML `sensors.encoders`).
struct EncoderParams {
  double noise{0.0};       ///< 1-sigma white noise on each joint angle θ_i [rad]
  double resolution{0.0};  ///< quantisation step of θ_i [rad] (0 = ideal)

  template <class V>
  void Visit(V& v) {
    v.Angle("noise_deg", noise,
            {.unit = "deg",
             .bounds = {0.0, 90.0},
             .doc = "1-sigma white noise on each measured joint angle theta_i, per servo sample (the joint rates are "
                    "not affected)",
             .source = "docs/sensors.md",
             .range_source = "an encoder of 4 counts a turn resolves 90°; real joint encoders resolve well under 1°"});
    v.Angle("resolution_deg", resolution,
            {.unit = "deg",
             .bounds = {0.0, 90.0},
             .doc = "quantisation step of the measured joint angles (rounded to the nearest multiple; 0 = ideal)",
             .source = "docs/sensors.md",
             .range_source = "an encoder of 4 counts a turn resolves 90°; real joint encoders resolve well under 1°"});
  }
};

/// YAML block `sensors`. `profile` sets every figure of the navigation sensors; the keys written
/// after it override single figures (the loader applies the profile as soon as it has read it).
struct SensorParams {
  SensorProfile profile{SensorProfile::kIdeal};
  int seed{1};  ///< seed of the sensor random sequences (independent of environment.seed)
  AhrsParams ahrs{};
  DvlParams dvl{};
  DepthParams depth{};
  FixParams fix{};
  EncoderParams encoders{};

  /// The navigation-sensor figures of a profile (encoders and seed untouched).
  static SensorParams Profile(SensorProfile profile);
  /// Replaces the navigation-sensor figures by those of `profile` (keeps seed and encoders).
  void ApplyProfile(SensorProfile p);

  template <class V>
  void Visit(V& v) {
    v.Enum("profile", profile, std::span<const EnumName<SensorProfile>>(kSensorProfileNames),
           {.doc = "sensor figures: ideal (the controller sees the true state, as in the paper), exact (every sensor "
                   "at its rate with no error, through the navigation filter) or mems_nav (navigation-grade MEMS AHRS, "
                   "DVL, depth sensor and USBL fixes); the keys below override single figures",
            .source = "docs/sensors.md"});
    if constexpr (requires { V::kLoadsValues; }) ApplyProfile(profile);
    v.Field("seed", seed,
            {.bounds = {0.0, 2147483647.0},
             .doc = "seed of the sensor random sequences (independent of environment.seed)",
             .source = "docs/sensors.md",
             .range_source = "a seed of the random generator: any non-negative 32-bit signed integer, as YAML, JSON "
                             "and Python carry it without loss"});
    v.Group("ahrs", ahrs);
    v.Group("dvl", dvl);
    v.Group("depth", depth);
    v.Group("fix", fix);
    v.Group("encoders", encoders);
  }
};

/// Appends a violation for every value of `p` outside its declared bounds or not finite (keys
/// `sensors.*`), for a sensor whose rate exceeds `vehicle_rate` or does not divide it, for a
/// latency that is not a whole number of vehicle periods, and for navigation-sensor figures given
/// with the `ideal` profile (which has no sensor model).
void CheckSensorParams(const SensorParams& p, double vehicle_rate, std::vector<Violation>& out);

/// The noise the navigation filter assumes, from the same figures the suite corrupts the samples
/// with: each sigma combined with its quantisation (σ² + q²/12) and floored at a small value
/// (docs/sensors.md, "What the filter is told"), so the `exact` profile has a well-posed filter.
NavSensorSpec NavSpecFromSensors(const SensorParams& p);

}  // namespace swan

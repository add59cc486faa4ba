#pragma once
/// Sensor disturbances: white Gaussian noise, constant biases and encoder quantisation added by
/// the simulator to the ideal SensorData of the plant before the controller sees it (YAML block
/// `sensors`, docs/sensors.md). The telemetry and the metrics keep the true state.
///
/// Usage: SensorModel sensors(params);  ...  SensorData seen = Measure(...); sensors.Apply(seen);
/// Apply draws its normal numbers in a fixed order from one std::mt19937_64 seeded with
/// `sensors.seed`, turned into Gaussians by the Marsaglia polar method on the engine's raw 64-bit
/// output (no std:: distribution), so a seed gives the same sequence with every standard library.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/signals.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// YAML block `sensors`. Every value 0 (the default) is an ideal sensor. Attitude and encoder
/// values are radians inside (degrees in the file); the rate values are kept in deg/s as written
/// (their keys end in `_deg_s`), SensorModel converts them.
struct SensorParams {
  int seed{1};                      ///< seed of the sensor-noise sequence (independent of environment.seed)
  double heading_noise{0.0};        ///< 1-sigma white noise on φ per sample [rad]
  double pitch_noise{0.0};          ///< 1-sigma on ψ [rad]
  double roll_noise{0.0};           ///< 1-sigma on ϑ [rad]
  double heading_bias{0.0};         ///< constant bias on φ [rad]
  double pitch_bias{0.0};           ///< constant bias on ψ [rad]
  double roll_bias{0.0};            ///< constant bias on ϑ [rad]
  double rate_noise_deg_s{0.0};     ///< 1-sigma on each of p, q, r [deg/s]
  Vec3 rate_bias_deg_s{Vec3::Zero()};  ///< bias of (p, q, r) [deg/s]
  double encoder_noise{0.0};        ///< 1-sigma on each joint angle θ_i [rad]
  double encoder_resolution{0.0};   ///< quantisation step of θ_i [rad] (0 = ideal)
  double position_noise_m{0.0};     ///< 1-sigma on each of x, y, z of p_0G [m]
  double velocity_noise_mps{0.0};   ///< 1-sigma on each of u, v, w [m/s]

  template <class V>
  void Visit(V& v) {
    v.Field("seed", seed, {.bounds = {0.0, 2147483647.0}, .doc = "seed of the sensor-noise random sequence (independent of environment.seed)", .source = "docs/sensors.md"});
    v.Angle("heading_noise_deg", heading_noise, {.unit = "deg", .bounds = {0.0, 90.0}, .doc = "1-sigma white noise on the measured heading, per sample", .source = "docs/sensors.md"});
    v.Angle("pitch_noise_deg", pitch_noise, {.unit = "deg", .bounds = {0.0, 90.0}, .doc = "1-sigma white noise on the measured pitch, per sample", .source = "docs/sensors.md"});
    v.Angle("roll_noise_deg", roll_noise, {.unit = "deg", .bounds = {0.0, 90.0}, .doc = "1-sigma white noise on the measured roll, per sample", .source = "docs/sensors.md"});
    v.Angle("heading_bias_deg", heading_bias, {.unit = "deg", .bounds = {-180.0, 180.0}, .doc = "constant bias of the measured heading", .source = "docs/sensors.md"});
    v.Angle("pitch_bias_deg", pitch_bias, {.unit = "deg", .bounds = {-90.0, 90.0}, .doc = "constant bias of the measured pitch", .source = "docs/sensors.md"});
    v.Angle("roll_bias_deg", roll_bias, {.unit = "deg", .bounds = {-180.0, 180.0}, .doc = "constant bias of the measured roll", .source = "docs/sensors.md"});
    v.Field("rate_noise_deg_s", rate_noise_deg_s, {.unit = "deg/s", .bounds = {0.0, 1000.0}, .doc = "1-sigma white noise on each measured body rate p, q, r, per sample", .source = "docs/sensors.md"});
    v.Field("rate_bias_deg_s", rate_bias_deg_s, {.unit = "deg/s", .bounds = {-1000.0, 1000.0}, .doc = "constant bias of the measured body rates (p, q, r)", .source = "docs/sensors.md"});
    v.Angle("encoder_noise_deg", encoder_noise, {.unit = "deg", .bounds = {0.0, 90.0}, .doc = "1-sigma white noise on each measured joint angle theta_i, per sample (the joint rates are not affected)", .source = "docs/sensors.md"});
    v.Angle("encoder_resolution_deg", encoder_resolution, {.unit = "deg", .bounds = {0.0, 90.0}, .doc = "quantisation step of the measured joint angles (rounded to the nearest multiple; 0 = ideal)", .source = "docs/sensors.md"});
    v.Field("position_noise_m", position_noise_m, {.unit = "m", .bounds = {0.0, 1000.0}, .doc = "1-sigma white noise on each world coordinate of the measured position of G", .source = "docs/sensors.md"});
    v.Field("velocity_noise_mps", velocity_noise_mps, {.unit = "m/s", .bounds = {0.0, 100.0}, .doc = "1-sigma white noise on each measured body velocity component u, v, w", .source = "docs/sensors.md"});
  }
};

/// Appends a violation for every value of `p` outside its declared bounds or not finite (keys
/// `sensors.*`). The YAML loader checks the same bounds; this also covers params set from C++.
void CheckSensorParams(const SensorParams& p, std::vector<Violation>& out);

/// Standard normal numbers from a std::mt19937_64 by the Marsaglia polar method. Only the raw
/// engine output (specified bit for bit by the C++ standard) and IEEE operations plus std::log
/// are used. Each accepted pair gives two numbers; the second is kept for the next call.
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
  double Next();
  /// Uniform in (−1, 1) with 53 random bits (never exactly ±1).
  double NextSymmetricUniform();

 private:
  std::mt19937_64 engine_;
  double spare_{0.0};
  bool has_spare_{false};
};

/// Corrupts SensorData with the configured noise, bias and quantisation. Holds its random state:
/// one instance per run. Apply never allocates.
class SensorModel {
 public:
  /// Does not validate (see CheckSensorParams).
  explicit SensorModel(const SensorParams& p);

  /// Adds bias and noise in place, in this order of channels (each drawing only when its sigma is
  /// non-zero): heading, pitch, roll, p, q, r, θ_1..3, x, y, z, u, v, w. Heading and roll are
  /// wrapped to (−π, π]; a pitch beyond ±π/2 is folded back with heading and roll turned by π
  /// (the same attitude). θ is quantised after its noise. With every value zero the data are
  /// left untouched and nothing is drawn.
  void Apply(SensorData& d);

  /// False when every value is zero (Apply is then the identity).
  bool active() const { return active_; }

 private:
  SensorParams p_;
  double rate_noise_{0.0};    // [rad/s]
  Vec3 rate_bias_{Vec3::Zero()};  // [rad/s]
  bool attitude_{false}, rates_{false}, encoders_{false}, position_{false}, velocity_{false};
  bool active_{false};
  GaussianSource gauss_;
};

}  // namespace swan

#pragma once
/// The sensor suite (docs/sensors.md): what the vehicle's instruments make of the true state.
/// Each navigation sensor (AHRS with gyros, DVL, depth, acoustic position fix) has its own rate,
/// white noise, bias (constant plus random walk), quantisation, latency, dropout and outlier
/// probability; the drives' encoders have noise and quantisation. All seeded and deterministic.
///
/// Usage, once per run:  SensorSuite suite(params, vehicle_period);
///   at every servo sample:   suite.ApplyDrive(sensed)            (encoders, in place)
///   at every vehicle tick k: suite.Sample(k, t, truth, samples)  (what arrives at the filter now)
/// With the `ideal` profile the simulator gives the controller the true state instead of the
/// filter's estimate (what the paper assumes) and Sample is not called.
///
/// Random numbers: every sensor draws its noise, its dropouts and its outliers from three
/// std::mt19937_64 of its own (seeded from `sensors.seed` and the stream's index), turned into Gaussians by the
/// Marsaglia polar method on the engine's raw 64-bit output (no std:: distribution), so a seed gives the same sequence
/// with every standard library, and configuring one sensor does not shift another's noise.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/params.hpp"
#include "swan/common/random.hpp"
#include "swan/common/signals.hpp"
#include "swan/common/types.hpp"
#include "swan/nav/nav_params.hpp"
#include "swan/sim/sensor_params.hpp"

namespace swan {

/// Standard normal numbers from a std::mt19937_64 by the Marsaglia polar method. Only the raw
/// engine output (specified bit for bit by the C++ standard) and IEEE operations plus std::log
/// are used. Each accepted pair gives two numbers; the second is kept for the next call.
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
  double Next();
  /// Uniform in (−1, 1) with 53 random bits (never exactly ±1).
  double NextSymmetricUniform();
  /// Uniform in (0, 1).
  double NextUniform() { return 0.5 * (NextSymmetricUniform() + 1.0); }

 private:
  std::mt19937_64 engine_;
  PolarNormal normal_;
};

/// The sensor suite of one run. Holds every sensor's random state, bias and pending (delayed)
/// samples; nothing allocates after construction.
class SensorSuite {
 public:
  /// Does not validate (see CheckSensorParams). `vehicle_period` [s] is the interval of Sample().
  SensorSuite(const SensorParams& p, double vehicle_period);

  /// True for the `ideal` profile: the controller is given the true state.
  bool ideal() const { return p_.profile == SensorProfile::kIdeal; }

  /// The encoders' noise and quantisation on θ, in place (called at every servo sample). Draws
  /// nothing when both are zero.
  void ApplyDrive(SensorData& d);

  /// Called at vehicle tick `tick` (time t = tick · vehicle_period) with the true state: every
  /// sensor due at this tick measures it, and `out` receives what arrives now (samples measured
  /// `latency` earlier), each with its `fresh` flag; samples lost to dropout are not delivered.
  void Sample(long tick, double t, const SensorData& truth, NavSamples& out);

  const SensorParams& params() const { return p_; }

 private:
  /// A sensor's timing: it measures every `every` vehicle ticks and delivers `delay` ticks later.
  struct Timing {
    long every{1};
    long delay{0};
  };
  /// Fixed-capacity queue of samples waiting for their delivery tick.
  template <class S>
  struct Pending {
    std::vector<S> items;  // ring buffer, capacity fixed at construction
    std::vector<long> due;
    std::size_t head{0}, size{0};
    void Init(std::size_t capacity);
    void Push(const S& s, long due_tick);
    bool PopDue(long tick, S& out);
  };

  AhrsSample MeasureAhrs(double t, const SensorData& truth);
  DvlSample MeasureDvl(double t, const SensorData& truth);
  DepthSample MeasureDepth(double t, const SensorData& truth);
  FixSample MeasureFix(double t, const SensorData& truth);
  Vec3 RandomDirection(GaussianSource& g);

  SensorParams p_;
  double vehicle_period_;
  Timing t_ahrs_, t_dvl_, t_depth_, t_fix_;
  Pending<AhrsSample> q_ahrs_;
  Pending<DvlSample> q_dvl_;
  Pending<DepthSample> q_depth_;
  Pending<FixSample> q_fix_;
  GaussianSource g_ahrs_, g_gyro_, g_dvl_, g_depth_, g_fix_, g_enc_;  // noise, one per sensor
  std::array<GaussianSource, 4> drop_;  // dropout events, one uniform per sample (AHRS, DVL, depth, fix)
  std::array<GaussianSource, 3> odd_;   // outlier events and their directions (DVL, depth, fix)
  double heading_walk_{0.0};            // accumulated heading-bias walk [rad]
  Vec3 gyro_bias_{Vec3::Zero()};        // current gyro bias [rad/s]
  Vec3 dvl_bias_{Vec3::Zero()};         // current DVL bias [m/s]
  double depth_bias_{0.0};              // current depth bias [m]
  bool encoders_{false};
};

}  // namespace swan

// Sensor noise, bias and encoder quantisation (docs/sensors.md).
#include "swan/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "swan/common/angles.hpp"
#include "swan/common/bounds_check.hpp"

namespace swan {
namespace {

/// Folds a pitch outside [−π/2, π/2] back into it; returns true when heading and roll must turn
/// by π to describe the same attitude ((φ, ψ, ϑ) and (φ+π, π−ψ, ϑ+π) are one rotation for the
/// Y–Z–X convention).
bool FoldPitch(double& pitch) {
  pitch = WrapPi(pitch);
  if (pitch > 0.5 * kPi) {
    pitch = kPi - pitch;
    return true;
  }
  if (pitch < -0.5 * kPi) {
    pitch = -kPi - pitch;
    return true;
  }
  return false;
}

/// The numeric fields of a params struct in visiting order, each as (key, up to three numbers).
class FlattenVisitor {
 public:
  std::vector<std::pair<std::string, Vec3>> values;
  void Field(std::string_view name, double& x, const FieldInfo&) {
    values.emplace_back(std::string(name), Vec3(x, 0.0, 0.0));
  }
  void Angle(std::string_view name, double& x, const FieldInfo& info) { Field(name, x, info); }
  void Field(std::string_view name, Vec3& x, const FieldInfo&) { values.emplace_back(std::string(name), x); }
};

/// Appends "prefix.key" for every field of `given` that differs from `reference`.
template <class P>
void DifferingKeys(const char* prefix, P given, P reference, std::vector<std::string>& out) {
  FlattenVisitor a, b;
  given.Visit(a);
  reference.Visit(b);
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (a.values[i].second != b.values[i].second) out.push_back(std::string(prefix) + "." + a.values[i].first);
  }
}

/// One sensor's rate and latency against the vehicle loop that samples it.
void CheckTiming(const std::string& key, double rate, double latency, double vehicle_rate,
                 std::vector<Violation>& out) {
  if (!(rate > 0.0) || !(vehicle_rate > 0.0)) return;  // the bounds report it
  const double ratio = vehicle_rate / rate;
  if (rate > vehicle_rate * (1.0 + 1e-9)) {
    out.push_back(
        {key + ".rate", FormatNumber(rate),
         "at most simulation.vehicle_rate = " + FormatNumber(vehicle_rate) + " Hz (the loop that samples it)"});
  } else if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    out.push_back({key + ".rate", FormatNumber(rate),
                   "a whole fraction of simulation.vehicle_rate = " + FormatNumber(vehicle_rate) +
                       " Hz (vehicle_rate / rate must be an integer)"});
  }
  const double ticks = latency * vehicle_rate;
  if (std::abs(ticks - std::round(ticks)) > 1e-9 * std::max(1.0, ticks)) {
    out.push_back({key + ".latency", FormatNumber(latency),
                   "a whole number of vehicle periods (1/" + FormatNumber(vehicle_rate) + " s)"});
  }
}

}  // namespace

SensorParams SensorParams::Profile(SensorProfile profile) {
  SensorParams p;
  p.ApplyProfile(profile);
  return p;
}

void SensorParams::ApplyProfile(SensorProfile prof) {
  profile = prof;
  ahrs = AhrsParams{};
  dvl = DvlParams{};
  depth = DepthParams{};
  fix = FixParams{};
  if (prof != SensorProfile::kMemsNav) return;
  // Figures of a navigation-grade MEMS AHRS, a 600 kHz-class DVL, a piezo-resistive depth sensor
  // and a USBL system (docs/sensors.md, "Profiles", with the data-sheet ranges they come from).
  ahrs.heading_noise = DegToRad(0.5);
  ahrs.pitch_noise = DegToRad(0.1);
  ahrs.roll_noise = DegToRad(0.1);
  ahrs.heading_bias_walk = DegToRad(0.005);
  ahrs.resolution = DegToRad(0.01);
  ahrs.gyro_noise_deg_s = 0.01;
  ahrs.gyro_bias_deg_s = Vec3(0.01, -0.01, 0.01);
  ahrs.gyro_bias_walk_deg_s = 0.0005;
  dvl.noise_mps = 0.005;
  dvl.resolution_mps = 0.001;
  dvl.dropout = 0.01;
  depth.noise_m = 0.02;
  depth.resolution_m = 0.001;
  fix.noise_m = 0.1;
  fix.latency = 0.5;
  fix.dropout = 0.05;
  fix.outlier = 0.02;
  fix.outlier_m = 5.0;
}

NavSensorSpec NavSpecFromSensors(const SensorParams& p) {
  auto sigma = [](double noise, double resolution, double floor) {
    return std::max(std::sqrt(noise * noise + resolution * resolution / 12.0), floor);
  };
  NavSensorSpec s;
  s.heading_sigma = sigma(p.ahrs.heading_noise, p.ahrs.resolution, DegToRad(0.01));
  s.pitch_sigma = sigma(p.ahrs.pitch_noise, p.ahrs.resolution, DegToRad(0.01));
  s.roll_sigma = sigma(p.ahrs.roll_noise, p.ahrs.resolution, DegToRad(0.01));
  s.gyro_sigma = sigma(DegToRad(p.ahrs.gyro_noise_deg_s), 0.0, DegToRad(0.001));
  s.gyro_bias_walk = DegToRad(p.ahrs.gyro_bias_walk_deg_s);
  s.ahrs_rate = p.ahrs.rate;
  s.dvl_sigma = sigma(p.dvl.noise_mps, p.dvl.resolution_mps, 0.001);
  s.depth_sigma = sigma(p.depth.noise_m, p.depth.resolution_m, 0.005);
  s.fix_sigma = sigma(p.fix.noise_m, 0.0, 0.01);
  s.fix_latency_max = p.fix.latency;
  return s;
}

void CheckSensorParams(const SensorParams& p, double vehicle_rate, std::vector<Violation>& out) {
  CheckBounds("sensors", p, out);
  if (p.profile != SensorProfile::kIdeal) {
    // With the ideal profile no navigation sensor is sampled, so their timing is not checked.
    CheckTiming("sensors.ahrs", p.ahrs.rate, p.ahrs.latency, vehicle_rate, out);
    CheckTiming("sensors.dvl", p.dvl.rate, p.dvl.latency, vehicle_rate, out);
    CheckTiming("sensors.depth", p.depth.rate, p.depth.latency, vehicle_rate, out);
    CheckTiming("sensors.fix", p.fix.rate, p.fix.latency, vehicle_rate, out);
    return;
  }
  std::vector<std::string> keys;
  DifferingKeys("sensors.ahrs", p.ahrs, AhrsParams{}, keys);
  DifferingKeys("sensors.dvl", p.dvl, DvlParams{}, keys);
  DifferingKeys("sensors.depth", p.depth, DepthParams{}, keys);
  DifferingKeys("sensors.fix", p.fix, FixParams{}, keys);
  for (const std::string& k : keys) {
    out.push_back({k, "(set)",
                   "not used with sensors.profile = ideal, which gives the controller the true state; "
                   "choose profile exact or mems_nav to model the navigation sensors"});
  }
}

// ---- Gaussian numbers -----------------------------------------------------------------------

double GaussianSource::NextSymmetricUniform() {
  // k has 53 random bits; (2k + 1 − 2^53) is an odd integer of magnitude < 2^53, so the quotient
  // is exact, symmetric about 0 and never 0 or ±1.
  constexpr double kTwo53 = 9007199254740992.0;
  const auto k = static_cast<double>(engine_() >> 11);
  return (2.0 * k + 1.0 - kTwo53) / kTwo53;
}

double GaussianSource::Next() {
  return normal_.Next([this] { return NextSymmetricUniform(); });
}

// ---- the suite ------------------------------------------------------------------------------

namespace {

/// An empty sample taken at t, marked fresh.
template <class S>
S FreshSample(double t) {
  S s;
  s.fresh = true;
  s.t = t;
  return s;
}

/// Seed of sensor `index`'s generator: SplitMix64 of (seed, index), so streams are unrelated.
std::uint64_t StreamSeed(int seed, std::uint64_t index) {
  return SplitMix64Mix(static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ULL + (index + 1) * 0xBF58476D1CE4E5B9ULL);
}

double Quantise(double x, double q) { return q > 0.0 ? q * std::round(x / q) : x; }

/// truth + bias + white noise, the bias first advanced by its random walk (`walk` per sample);
/// draws the walk's number, then the noise's (each only when non-zero). Corrupt3 per component.
double Corrupt(double truth, double& bias, double walk, double noise, GaussianSource& g) {
  if (walk != 0.0) bias += walk * g.Next();
  return truth + bias + (noise != 0.0 ? noise * g.Next() : 0.0);
}

Vec3 Corrupt3(const Vec3& truth, Vec3& bias, double walk, double noise, GaussianSource& g) {
  Vec3 out;
  for (int k = 0; k < 3; ++k) out[k] = Corrupt(truth[k], bias[k], walk, noise, g);
  return out;
}

long Ticks(double seconds, double period) { return std::max(0L, std::lround(seconds / period)); }

}  // namespace

template <class S>
void SensorSuite::Pending<S>::Init(std::size_t capacity) {
  items.assign(capacity, S{});
  due.assign(capacity, 0);
  head = size = 0;
}

template <class S>
void SensorSuite::Pending<S>::Push(const S& s, long due_tick) {
  if (size == items.size()) {  // cannot happen with the capacity of the constructor; drop the oldest
    head = (head + 1) % items.size();
    --size;
  }
  const std::size_t slot = (head + size) % items.size();
  items[slot] = s;
  due[slot] = due_tick;
  ++size;
}

template <class S>
bool SensorSuite::Pending<S>::PopDue(long tick, S& out) {
  if (size == 0 || due[head] > tick) return false;
  out = items[head];
  head = (head + 1) % items.size();
  --size;
  return true;
}

SensorSuite::SensorSuite(const SensorParams& p, double vehicle_period)
    : p_(p),
      vehicle_period_(vehicle_period),
      g_ahrs_(StreamSeed(p.seed, 0)),
      g_gyro_(StreamSeed(p.seed, 1)),
      g_dvl_(StreamSeed(p.seed, 2)),
      g_depth_(StreamSeed(p.seed, 3)),
      g_fix_(StreamSeed(p.seed, 4)),
      g_enc_(StreamSeed(p.seed, 5)),
      drop_{GaussianSource(StreamSeed(p.seed, 6)), GaussianSource(StreamSeed(p.seed, 7)),
            GaussianSource(StreamSeed(p.seed, 8)), GaussianSource(StreamSeed(p.seed, 9))},
      odd_{GaussianSource(StreamSeed(p.seed, 10)), GaussianSource(StreamSeed(p.seed, 11)),
           GaussianSource(StreamSeed(p.seed, 12))} {
  auto timing = [&](double rate, double latency) {
    Timing t;
    t.every = std::max(1L, std::lround(1.0 / (rate * vehicle_period)));
    t.delay = Ticks(latency, vehicle_period);
    return t;
  };
  t_ahrs_ = timing(p.ahrs.rate, p.ahrs.latency);
  t_dvl_ = timing(p.dvl.rate, p.dvl.latency);
  t_depth_ = timing(p.depth.rate, p.depth.latency);
  t_fix_ = timing(p.fix.rate, p.fix.latency);
  auto capacity = [](const Timing& t) { return static_cast<std::size_t>(t.delay / t.every + 2); };
  q_ahrs_.Init(capacity(t_ahrs_));
  q_dvl_.Init(capacity(t_dvl_));
  q_depth_.Init(capacity(t_depth_));
  q_fix_.Init(capacity(t_fix_));
  gyro_bias_ = DegToRad(1.0) * p.ahrs.gyro_bias_deg_s;
  dvl_bias_ = p.dvl.bias_mps;
  depth_bias_ = p.depth.bias_m;
  encoders_ = p.encoders.noise != 0.0 || p.encoders.resolution != 0.0;
}

void SensorSuite::ApplyDrive(SensorData& d) {
  if (!encoders_) return;
  for (int k = 0; k < 3; ++k) {
    if (p_.encoders.noise != 0.0) d.theta[k] += p_.encoders.noise * g_enc_.Next();
    d.theta[k] = Quantise(d.theta[k], p_.encoders.resolution);
  }
}

Vec3 SensorSuite::RandomDirection(GaussianSource& g) {
  Vec3 d(g.Next(), g.Next(), g.Next());
  const double n = d.norm();
  return n > 0.0 ? Vec3(d / n) : Vec3(Vec3::UnitX());
}

AhrsSample SensorSuite::MeasureAhrs(double t, const SensorData& truth) {
  const AhrsParams& a = p_.ahrs;
  const double period = static_cast<double>(t_ahrs_.every) * vehicle_period_;
  auto s = FreshSample<AhrsSample>(t);
  if (a.heading_bias_walk != 0.0) heading_walk_ += a.heading_bias_walk * std::sqrt(period) * g_ahrs_.Next();
  double h = truth.heading + a.heading_bias + heading_walk_;
  double th = truth.pitch + a.pitch_bias;
  double r = truth.roll + a.roll_bias;
  if (a.heading_noise != 0.0) h += a.heading_noise * g_ahrs_.Next();
  if (a.pitch_noise != 0.0) th += a.pitch_noise * g_ahrs_.Next();
  if (a.roll_noise != 0.0) r += a.roll_noise * g_ahrs_.Next();
  if (FoldPitch(th)) {  // the same attitude, as an attitude sensor reports it
    h += kPi;
    r += kPi;
  }
  s.heading = Quantise(WrapPi(h), a.resolution);
  s.pitch = Quantise(th, a.resolution);
  s.roll = Quantise(WrapPi(r), a.resolution);
  s.gyro = Corrupt3(truth.w_b, gyro_bias_, DegToRad(a.gyro_bias_walk_deg_s) * std::sqrt(period),
                    DegToRad(a.gyro_noise_deg_s), g_gyro_);
  return s;
}

DvlSample SensorSuite::MeasureDvl(double t, const SensorData& truth) {
  const DvlParams& d = p_.dvl;
  const double period = static_cast<double>(t_dvl_.every) * vehicle_period_;
  auto s = FreshSample<DvlSample>(t);
  s.v_b = Corrupt3(truth.v_b, dvl_bias_, d.bias_walk_mps * std::sqrt(period), d.noise_mps, g_dvl_);
  if (d.outlier > 0.0 && odd_[0].NextUniform() < d.outlier) s.v_b += d.outlier_mps * RandomDirection(odd_[0]);
  for (int k = 0; k < 3; ++k) s.v_b[k] = Quantise(s.v_b[k], d.resolution_mps);
  return s;
}

DepthSample SensorSuite::MeasureDepth(double t, const SensorData& truth) {
  const DepthParams& d = p_.depth;
  const double period = static_cast<double>(t_depth_.every) * vehicle_period_;
  auto s = FreshSample<DepthSample>(t);
  double z = Corrupt(-truth.p_0G.y(), depth_bias_, d.bias_walk_m * std::sqrt(period), d.noise_m, g_depth_);
  if (d.outlier > 0.0 && odd_[1].NextUniform() < d.outlier)
    z += (odd_[1].NextSymmetricUniform() < 0.0 ? -1.0 : 1.0) * d.outlier_m;
  s.depth = Quantise(z, d.resolution_m);
  return s;
}

FixSample SensorSuite::MeasureFix(double t, const SensorData& truth) {
  const FixParams& f = p_.fix;
  auto s = FreshSample<FixSample>(t);
  s.p_0G = truth.p_0G;
  if (f.noise_m != 0.0) {
    for (int k = 0; k < 3; ++k) s.p_0G[k] += f.noise_m * g_fix_.Next();
  }
  if (f.outlier > 0.0 && odd_[2].NextUniform() < f.outlier) s.p_0G += f.outlier_m * RandomDirection(odd_[2]);
  return s;
}

void SensorSuite::Sample(long tick, double t, const SensorData& truth, NavSamples& out) {
  out.t = t;
  out.ahrs.fresh = out.dvl.fresh = out.depth.fresh = out.fix.fresh = false;
  // Measure what is due now (draws in a fixed order per sensor), then deliver what is due now.
  // A lost sample still draws its noise, and the dropout and outlier events come from streams of
  // their own (one uniform per sample for the dropout, drawn whatever its probability), so
  // turning dropout or outliers on does not shift any sensor's noise.
  if (tick % t_ahrs_.every == 0) {
    const AhrsSample s = MeasureAhrs(t, truth);
    if (!(drop_[0].NextUniform() < p_.ahrs.dropout)) q_ahrs_.Push(s, tick + t_ahrs_.delay);
  }
  if (tick % t_dvl_.every == 0) {
    const DvlSample s = MeasureDvl(t, truth);
    if (!(drop_[1].NextUniform() < p_.dvl.dropout)) q_dvl_.Push(s, tick + t_dvl_.delay);
  }
  if (tick % t_depth_.every == 0) {
    const DepthSample s = MeasureDepth(t, truth);
    if (!(drop_[2].NextUniform() < p_.depth.dropout)) q_depth_.Push(s, tick + t_depth_.delay);
  }
  if (tick % t_fix_.every == 0) {
    const FixSample s = MeasureFix(t, truth);
    if (!(drop_[3].NextUniform() < p_.fix.dropout)) q_fix_.Push(s, tick + t_fix_.delay);
  }
  // At most one sample per sensor is due per tick (delay is fixed, samples are spaced by `every`).
  q_ahrs_.PopDue(tick, out.ahrs);
  q_dvl_.PopDue(tick, out.dvl);
  q_depth_.PopDue(tick, out.depth);
  q_fix_.PopDue(tick, out.fix);
}

}  // namespace swan

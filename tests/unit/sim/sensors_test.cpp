// The sensor suite (`sensors` block): per-channel noise, bias and quantisation against the
// configured figures, rates and latencies, dropout and outliers, bias random walks, independent
// and reproducible random streams, the Gaussian generator against the normal law and the polar
// method, the encoders, the profiles and the key plumbing (YAML, --set, resolved file, key list),
// and every kind of bad input with file, line and key.
//
// Every statistical bound is 5 standard errors of the statistic under a correct implementation
// (for a normal statistic a false alarm below 6e-7 per check), never a figure read off a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/sensors.hpp"

namespace swan {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kPeriod = 0.01;  // the vehicle loop at 100 Hz (the scenario default)

// ---- helpers ---------------------------------------------------------------------------------

/// A state away from every wrap-around, with values that are no multiples of anything.
SensorData Truth() {
  SensorData d;
  d.t = 12.5;
  d.theta = Vec3(1.2345678, -7.7654321, 100.0987);
  d.theta_rate = Vec3(0.11, -0.22, 0.33);
  d.motor_current = Vec3(1.5, -0.25, 0.0);
  d.prop_speed = 12.25;
  d.p_0G = Vec3(3.0, -4.5, 17.25);
  d.v_b = Vec3(1.1, -0.05, 0.02);
  d.heading = 0.7;
  d.pitch = -0.2;
  d.roll = 0.15;
  d.w_b = Vec3(0.01, -0.02, 0.03);
  return d;
}

/// A truth whose every navigation value encodes the time, so a sample tells which instant it
/// describes (the angles stay far from ±π and ±π/2 for t < 100 s).
SensorData TimeTruth(double t) {
  SensorData d = Truth();
  d.t = t;
  d.p_0G = Vec3(t, -1.0 - t, 2.0 * t);
  d.v_b = Vec3(0.5 + t, -t, 0.25 * t);
  d.heading = 0.1 + 0.01 * t;
  d.pitch = 0.05 - 0.001 * t;
  d.roll = -0.2 + 0.002 * t;
  d.w_b = Vec3(1e-3 * t, 2e-3 * t, -1e-3 * t);
  return d;
}

double TickTime(long k) { return static_cast<double>(k) * kPeriod; }

/// What the filter receives at every vehicle tick 0..ticks−1 of a run at 100 Hz.
std::vector<NavSamples> RunSuite(
    const SensorParams& p, long ticks,
    const std::function<SensorData(double)>& truth_at = [](double) { return Truth(); }) {
  SensorSuite suite(p, kPeriod);
  std::vector<NavSamples> out(static_cast<std::size_t>(ticks));
  for (long k = 0; k < ticks; ++k) {
    const double t = TickTime(k);
    suite.Sample(k, t, truth_at(t), out[static_cast<std::size_t>(k)]);
  }
  return out;
}

std::vector<double> Values(const AhrsSample& s) {
  return {static_cast<double>(s.fresh), s.t, s.heading, s.pitch, s.roll, s.gyro.x(), s.gyro.y(), s.gyro.z()};
}
std::vector<double> Values(const DvlSample& s) {
  return {static_cast<double>(s.fresh), s.t, s.v_b.x(), s.v_b.y(), s.v_b.z()};
}
std::vector<double> Values(const DepthSample& s) { return {static_cast<double>(s.fresh), s.t, s.depth}; }
std::vector<double> Values(const FixSample& s) {
  return {static_cast<double>(s.fresh), s.t, s.p_0G.x(), s.p_0G.y(), s.p_0G.z()};
}
template <class S>
bool SameBits(const S& a, const S& b) {
  const std::vector<double> va = Values(a), vb = Values(b);
  return std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)) == 0;
}

bool SameBits(const SensorData& a, const SensorData& b) {
  const auto fields = [](const SensorData& d) {
    std::vector<double> v{d.t, d.prop_speed, d.heading, d.pitch, d.roll};
    for (const Vec3* x : {&d.theta, &d.theta_rate, &d.motor_current, &d.p_0G, &d.v_b, &d.w_b}) {
      v.insert(v.end(), x->data(), x->data() + 3);
    }
    return v;
  };
  const std::vector<double> fa = fields(a), fb = fields(b);
  return std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(double)) == 0;
}

/// Every value of a SensorParams as (dotted key, number) in visiting order; enums by index.
class Flatten {
 public:
  explicit Flatten(std::string prefix = "sensors") : prefix_(std::move(prefix)) {}
  std::vector<std::pair<std::string, double>> values;
  void Field(std::string_view n, double& x, const FieldInfo&) { values.emplace_back(Key(n), x); }
  void Angle(std::string_view n, double& x, const FieldInfo&) { values.emplace_back(Key(n), x); }
  void Field(std::string_view n, int& x, const FieldInfo&) { values.emplace_back(Key(n), x); }
  void Field(std::string_view n, Vec3& x, const FieldInfo&) {
    for (int k = 0; k < 3; ++k) values.emplace_back(Key(n) + "[" + std::to_string(k) + "]", x[k]);
  }
  template <class E>
  void Enum(std::string_view n, E& e, std::span<const EnumName<E>>, const FieldInfo&) {
    values.emplace_back(Key(n), static_cast<double>(e));
  }
  template <class Sub>
  void Group(std::string_view n, Sub& sub) {
    Flatten inner(Key(n));
    sub.Visit(inner);
    values.insert(values.end(), inner.values.begin(), inner.values.end());
  }

 private:
  std::string Key(std::string_view n) const { return prefix_ + "." + std::string(n); }
  std::string prefix_;
};

std::vector<std::pair<std::string, double>> Flat(SensorParams p) {
  Flatten f;
  p.Visit(f);
  return f.values;
}

/// The keys whose values differ (bit for bit) between two parameter sets.
std::vector<std::string> DifferingKeys(const SensorParams& a, const SensorParams& b) {
  const auto fa = Flat(a), fb = Flat(b);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (std::memcmp(&fa[i].second, &fb[i].second, sizeof(double)) != 0) out.push_back(fa[i].first);
  }
  return out;
}

SensorParams ParamsFromYaml(const std::string& sensors_block, const std::vector<std::string>& overrides = {}) {
  return LoadScenarioText("sensors:\n" + sensors_block, "sensors_test.yaml", overrides).sensors;
}

struct Moments {
  double mean{0.0};
  double sd{0.0};
};
Moments MeanAndSd(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  return m;
}

/// 5 binomial standard errors of a fraction with probability p over n trials.
double BinomialBound(double p, long n) { return 5.0 * std::sqrt(p * (1.0 - p) / static_cast<double>(n)); }

// ---- per-channel statistics --------------------------------------------------------------------

struct Channel {
  const char* name;
  std::function<double(const NavSamples&)> measured;
  std::function<double(const SensorData&)> truth;
  double bias;   // expected, in the unit of the sample (rad, rad/s, m/s, m)
  double sigma;  // expected
};

TEST(SensorSuite, SampleMeanAndSpreadMatchTheConfiguredBiasAndSigmaOnEveryChannel) {
  // Figures as written in the file (degrees, deg/s): the expectations below are converted by hand,
  // so the units of every key are tested too. Every sensor at the vehicle rate: one sample a tick.
  const SensorParams p = ParamsFromYaml(
      "  profile: exact\n"
      "  seed: 42\n"
      "  ahrs:\n"
      "    heading_noise_deg: 2\n    pitch_noise_deg: 0.5\n    roll_noise_deg: 1\n"
      "    heading_bias_deg: 3\n    pitch_bias_deg: -1\n    roll_bias_deg: 0.25\n"
      "    gyro_noise_deg_s: 0.3\n    gyro_bias_deg_s: [0.1, -0.2, 0.4]\n"
      "  dvl:\n    rate: 100\n    noise_mps: 0.02\n    bias_mps: [0.01, -0.03, 0.05]\n"
      "  depth:\n    rate: 100\n    noise_m: 0.05\n    bias_m: 0.3\n"
      "  fix:\n    rate: 100\n    noise_m: 0.7\n");
  const std::vector<Channel> channels{
      {"heading", [](const NavSamples& s) { return s.ahrs.heading; }, [](const SensorData& d) { return d.heading; },
       3 * kDeg, 2 * kDeg},
      {"pitch", [](const NavSamples& s) { return s.ahrs.pitch; }, [](const SensorData& d) { return d.pitch; },
       -1 * kDeg, 0.5 * kDeg},
      {"roll", [](const NavSamples& s) { return s.ahrs.roll; }, [](const SensorData& d) { return d.roll; }, 0.25 * kDeg,
       1 * kDeg},
      {"gyro p", [](const NavSamples& s) { return s.ahrs.gyro.x(); }, [](const SensorData& d) { return d.w_b.x(); },
       0.1 * kDeg, 0.3 * kDeg},
      {"gyro q", [](const NavSamples& s) { return s.ahrs.gyro.y(); }, [](const SensorData& d) { return d.w_b.y(); },
       -0.2 * kDeg, 0.3 * kDeg},
      {"gyro r", [](const NavSamples& s) { return s.ahrs.gyro.z(); }, [](const SensorData& d) { return d.w_b.z(); },
       0.4 * kDeg, 0.3 * kDeg},
      {"dvl u", [](const NavSamples& s) { return s.dvl.v_b.x(); }, [](const SensorData& d) { return d.v_b.x(); }, 0.01,
       0.02},
      {"dvl v", [](const NavSamples& s) { return s.dvl.v_b.y(); }, [](const SensorData& d) { return d.v_b.y(); }, -0.03,
       0.02},
      {"dvl w", [](const NavSamples& s) { return s.dvl.v_b.z(); }, [](const SensorData& d) { return d.v_b.z(); }, 0.05,
       0.02},
      {"depth", [](const NavSamples& s) { return s.depth.depth; }, [](const SensorData& d) { return -d.p_0G.y(); }, 0.3,
       0.05},
      {"fix x", [](const NavSamples& s) { return s.fix.p_0G.x(); }, [](const SensorData& d) { return d.p_0G.x(); }, 0.0,
       0.7},
      {"fix y", [](const NavSamples& s) { return s.fix.p_0G.y(); }, [](const SensorData& d) { return d.p_0G.y(); }, 0.0,
       0.7},
      {"fix z", [](const NavSamples& s) { return s.fix.p_0G.z(); }, [](const SensorData& d) { return d.p_0G.z(); }, 0.0,
       0.7},
  };

  constexpr long kN = 40000;
  const SensorData truth = Truth();
  const std::vector<NavSamples> out = RunSuite(p, kN);
  std::vector<std::vector<double>> err(channels.size(), std::vector<double>(kN));
  for (long n = 0; n < kN; ++n) {
    const NavSamples& s = out[static_cast<std::size_t>(n)];
    ASSERT_TRUE(s.ahrs.fresh && s.dvl.fresh && s.depth.fresh && s.fix.fresh) << n;
    for (std::size_t c = 0; c < channels.size(); ++c) err[c][n] = channels[c].measured(s) - channels[c].truth(truth);
  }

  // Mean: sigma/sqrt(N). Sample standard deviation of a normal sample: sigma/sqrt(2(N-1)). Lag-1
  // autocorrelation (white noise) and the correlation of neighbouring channels: 1/sqrt(N).
  const double sqrt_n = std::sqrt(static_cast<double>(kN));
  std::vector<Moments> m(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    SCOPED_TRACE(channels[c].name);
    m[c] = MeanAndSd(err[c]);
    const double sigma = channels[c].sigma;
    EXPECT_NEAR(m[c].mean, channels[c].bias, 5.0 * sigma / sqrt_n);
    EXPECT_NEAR(m[c].sd, sigma, 5.0 * sigma / std::sqrt(2.0 * (kN - 1)));
    double lag = 0.0;
    for (long n = 1; n < kN; ++n) lag += (err[c][n] - m[c].mean) * (err[c][n - 1] - m[c].mean);
    EXPECT_LT(std::abs(lag / ((kN - 1) * m[c].sd * m[c].sd)), 5.0 / sqrt_n);
    std::printf("  %-8s mean %+.6g (bias %+.6g)  sd %.6g (sigma %.6g)\n", channels[c].name, m[c].mean, channels[c].bias,
                m[c].sd, sigma);
  }
  for (std::size_t c = 1; c < channels.size(); ++c) {
    double cross = 0.0;
    for (long n = 0; n < kN; ++n) cross += (err[c][n] - m[c].mean) * (err[c - 1][n] - m[c - 1].mean);
    EXPECT_LT(std::abs(cross / ((kN - 1) * m[c].sd * m[c - 1].sd)), 5.0 / sqrt_n)
        << channels[c - 1].name << " vs " << channels[c].name;
  }
}

TEST(SensorSuite, QuantisedValuesAreMultiplesOfTheStepWithinHalfAStepOfTheUnquantisedOnes) {
  // Quantisation draws no numbers: the same seed without resolution gives the unquantised values.
  const std::string figures =
      "  profile: exact\n  seed: 9\n"
      "  ahrs:\n    heading_noise_deg: 0.5\n    pitch_noise_deg: 0.5\n    roll_noise_deg: 0.5\n";
  const std::string dvl_depth =
      "  dvl:\n    rate: 100\n    noise_mps: 0.02\n  depth:\n    rate: 100\n    noise_m: 0.05\n";
  const SensorParams raw = ParamsFromYaml(figures + dvl_depth);
  const SensorParams q = ParamsFromYaml(figures + "    resolution_deg: 0.05\n" + dvl_depth,
                                        {"sensors.dvl.resolution_mps=0.002", "sensors.depth.resolution_m=0.01"});
  ASSERT_EQ(q.ahrs.resolution, 0.05 * kDeg);
  constexpr long kN = 20000;
  const std::vector<NavSamples> a = RunSuite(raw, kN), b = RunSuite(q, kN);
  struct Q {
    const char* name;
    double step;
    std::function<double(const NavSamples&)> value;
    std::vector<double> err;
  };
  std::vector<Q> channels{
      {"heading", 0.05 * kDeg, [](const NavSamples& s) { return s.ahrs.heading; }, {}},
      {"pitch", 0.05 * kDeg, [](const NavSamples& s) { return s.ahrs.pitch; }, {}},
      {"roll", 0.05 * kDeg, [](const NavSamples& s) { return s.ahrs.roll; }, {}},
      {"dvl u", 0.002, [](const NavSamples& s) { return s.dvl.v_b.x(); }, {}},
      {"dvl v", 0.002, [](const NavSamples& s) { return s.dvl.v_b.y(); }, {}},
      {"dvl w", 0.002, [](const NavSamples& s) { return s.dvl.v_b.z(); }, {}},
      {"depth", 0.01, [](const NavSamples& s) { return s.depth.depth; }, {}},
  };
  for (long n = 0; n < kN; ++n) {
    for (Q& c : channels) {
      const double raw_value = c.value(a[static_cast<std::size_t>(n)]);
      const double value = c.value(b[static_cast<std::size_t>(n)]);
      const double steps = value / c.step;
      ASSERT_NEAR(steps, std::round(steps), 1e-9 * std::max(1.0, std::abs(steps))) << c.name << " " << n;
      ASSERT_LE(std::abs(value - raw_value), 0.5 * c.step * (1.0 + 1e-9)) << c.name << " " << n;
      c.err.push_back(value - raw_value);
    }
  }
  // The gyros are not quantised by the angle resolution.
  EXPECT_EQ(a[7].ahrs.gyro, b[7].ahrs.gyro);
  // With the noise much larger than the step the rounding error is uniform on [−q/2, q/2]: mean 0
  // (SE q/sqrt(12 N)) and mean square q²/12 (SE of e² is q²/sqrt(180 N)).
  for (const Q& c : channels) {
    SCOPED_TRACE(c.name);
    double sum = 0.0, sq = 0.0;
    for (double e : c.err) {
      sum += e;
      sq += e * e;
    }
    EXPECT_NEAR(sum / kN, 0.0, 5.0 * c.step / std::sqrt(12.0 * kN));
    EXPECT_NEAR(sq / kN, c.step * c.step / 12.0, 5.0 * c.step * c.step / std::sqrt(180.0 * kN));
  }
}

TEST(SensorSuite, HeadingAndRollWrapIntoMinusPiPi) {
  SensorParams p = SensorParams::Profile(SensorProfile::kExact);
  p.ahrs.heading_bias = DegToRad(2.0);
  p.ahrs.roll_bias = DegToRad(-3.0);
  SensorSuite suite(p, kPeriod);
  SensorData d = Truth();
  d.heading = kPi - 0.01;
  d.roll = -kPi + 0.02;
  NavSamples s;
  suite.Sample(0, 0.0, d, s);
  ASSERT_TRUE(s.ahrs.fresh);
  EXPECT_NEAR(s.ahrs.heading, -kPi - 0.01 + DegToRad(2.0), 1e-12);
  EXPECT_NEAR(s.ahrs.roll, kPi + 0.02 - DegToRad(3.0), 1e-12);

  // Large heading noise around ±π: always in (−π, π], centred on the truth modulo 2π.
  SensorParams q = SensorParams::Profile(SensorProfile::kExact);
  q.ahrs.heading_noise = DegToRad(30.0);
  SensorSuite noisy(q, kPeriod);
  constexpr int kN = 20000;
  double sum = 0.0, ss = 0.0;
  SensorData x = Truth();
  x.heading = kPi - 0.05;
  for (int n = 0; n < kN; ++n) {
    noisy.Sample(n, TickTime(n), x, s);
    ASSERT_GT(s.ahrs.heading, -kPi);
    ASSERT_LE(s.ahrs.heading, kPi);
    const double e = WrapPi(s.ahrs.heading - x.heading);
    sum += e;
    ss += e * e;
  }
  const double sigma = DegToRad(30.0);
  EXPECT_NEAR(sum / kN, 0.0, 5.0 * sigma / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(ss / kN), sigma, 5.0 * sigma / std::sqrt(2.0 * kN));
}

TEST(SensorSuite, APitchPushedPastTheVerticalDescribesTheSameAttitude) {
  for (double sign : {1.0, -1.0}) {
    SensorParams p = SensorParams::Profile(SensorProfile::kExact);
    p.ahrs.pitch_bias = sign * DegToRad(5.0);
    SensorSuite suite(p, kPeriod);
    SensorData d = Truth();
    d.pitch = sign * DegToRad(88.0);
    const Mat3 expected = RotationFromEuler({d.heading, sign * DegToRad(93.0), d.roll});
    NavSamples s;
    suite.Sample(0, 0.0, d, s);
    EXPECT_NEAR(s.ahrs.pitch, sign * DegToRad(87.0), 1e-12);
    EXPECT_NEAR(std::abs(WrapPi(s.ahrs.heading - d.heading)), kPi, 1e-12);
    EXPECT_LE(s.ahrs.heading, kPi);
    EXPECT_GT(s.ahrs.heading, -kPi);
    EXPECT_LT((RotationFromEuler({s.ahrs.heading, s.ahrs.pitch, s.ahrs.roll}) - expected).norm(), 1e-12);
  }
}

// ---- rates and latency -----------------------------------------------------------------------

TEST(SensorSuite, EachSensorDeliversAtItsRateAndDescribesTheInstantItMeasured) {
  // Default rates: AHRS 100 Hz, DVL 5 Hz, depth 10 Hz, fixes 1 Hz; `exact` has no error, so each
  // sample equals the truth of its own time bit for bit.
  const SensorParams p = ParamsFromYaml("  profile: exact\n");
  ASSERT_EQ(p.ahrs.rate, 100.0);
  ASSERT_EQ(p.dvl.rate, 5.0);
  ASSERT_EQ(p.depth.rate, 10.0);
  ASSERT_EQ(p.fix.rate, 1.0);
  constexpr long kSeconds = 30, kN = 100 * kSeconds;
  const std::vector<NavSamples> out = RunSuite(p, kN, TimeTruth);
  long ahrs = 0, dvl = 0, depth = 0, fix = 0;
  for (long k = 0; k < kN; ++k) {
    SCOPED_TRACE(k);
    const NavSamples& s = out[static_cast<std::size_t>(k)];
    const double t = TickTime(k);
    const SensorData truth = TimeTruth(t);
    EXPECT_EQ(s.t, t);
    ASSERT_EQ(s.ahrs.fresh, true);
    ASSERT_EQ(s.dvl.fresh, k % 20 == 0);
    ASSERT_EQ(s.depth.fresh, k % 10 == 0);
    ASSERT_EQ(s.fix.fresh, k % 100 == 0);
    ahrs += s.ahrs.fresh;
    dvl += s.dvl.fresh;
    depth += s.depth.fresh;
    fix += s.fix.fresh;
    EXPECT_EQ(s.ahrs.t, t);
    EXPECT_EQ(s.ahrs.heading, truth.heading);
    EXPECT_EQ(s.ahrs.pitch, truth.pitch);
    EXPECT_EQ(s.ahrs.roll, truth.roll);
    EXPECT_EQ(s.ahrs.gyro, truth.w_b);
    if (s.dvl.fresh) {
      EXPECT_EQ(s.dvl.t, t);
      EXPECT_EQ(s.dvl.v_b, truth.v_b);
    }
    if (s.depth.fresh) {
      EXPECT_EQ(s.depth.t, t);
      EXPECT_EQ(s.depth.depth, -truth.p_0G.y());
    }
    if (s.fix.fresh) {
      EXPECT_EQ(s.fix.t, t);
      EXPECT_EQ(s.fix.p_0G, truth.p_0G);
    }
  }
  EXPECT_EQ(ahrs, 100 * kSeconds);
  EXPECT_EQ(dvl, 5 * kSeconds);
  EXPECT_EQ(depth, 10 * kSeconds);
  EXPECT_EQ(fix, 1 * kSeconds);
}

TEST(SensorSuite, ALateSampleDescribesTheTruthOfItsLatencyEarlierAndArrivesThatMuchLater) {
  // Latencies of 3, 10, 20 and 50 vehicle periods; the truth encodes the time, so the value of a
  // sample tells which instant it describes.
  SensorParams p = ParamsFromYaml(
      "  profile: exact\n"
      "  ahrs: {latency: 0.03}\n  dvl: {latency: 0.1}\n  depth: {latency: 0.2}\n  fix: {latency: 0.5}\n");
  struct Expect {
    const char* name;
    long every, delay;
  };
  const Expect ahrs{"ahrs", 1, 3}, dvl{"dvl", 20, 10}, depth{"depth", 10, 20}, fix{"fix", 100, 50};
  constexpr long kN = 1000;
  const std::vector<NavSamples> out = RunSuite(p, kN, TimeTruth);
  long counts[4] = {0, 0, 0, 0};
  // Fresh exactly `delay` ticks after a measuring tick, and describing that tick.
  auto check = [&](const Expect& e, bool fresh, double sample_t, long k, long& count) {
    const bool due = k >= e.delay && (k - e.delay) % e.every == 0;
    EXPECT_EQ(fresh, due) << e.name << " at tick " << k;
    if (!fresh) return false;
    ++count;
    EXPECT_EQ(sample_t, TickTime(k - e.delay)) << e.name << " at tick " << k;
    return true;
  };
  for (long k = 0; k < kN; ++k) {
    const NavSamples& s = out[static_cast<std::size_t>(k)];
    if (check(ahrs, s.ahrs.fresh, s.ahrs.t, k, counts[0])) {
      const SensorData then = TimeTruth(s.ahrs.t);
      EXPECT_EQ(s.ahrs.heading, then.heading);
      EXPECT_EQ(s.ahrs.roll, then.roll);
      EXPECT_EQ(s.ahrs.gyro, then.w_b);
    }
    if (check(dvl, s.dvl.fresh, s.dvl.t, k, counts[1])) {
      EXPECT_EQ(s.dvl.v_b, TimeTruth(s.dvl.t).v_b);
    }
    if (check(depth, s.depth.fresh, s.depth.t, k, counts[2])) {
      EXPECT_EQ(s.depth.depth, -TimeTruth(s.depth.t).p_0G.y());
    }
    if (check(fix, s.fix.fresh, s.fix.t, k, counts[3])) {
      EXPECT_EQ(s.fix.p_0G, TimeTruth(s.fix.t).p_0G);
      EXPECT_NEAR(s.fix.p_0G.x(), TickTime(k) - 0.5, 1e-12);  // 50 ticks before it arrived
    }
  }
  // Every measurement whose delivery tick lies inside the run arrived, none twice.
  EXPECT_EQ(counts[0], kN - 3);
  EXPECT_EQ(counts[1], (kN - 10 + 19) / 20);
  EXPECT_EQ(counts[2], (kN - 20 + 9) / 10);
  EXPECT_EQ(counts[3], (kN - 50 + 99) / 100);
  // The first fix (measured at t = 0) arrives at tick 50.
  EXPECT_FALSE(out[49].fix.fresh);
  EXPECT_TRUE(out[50].fix.fresh);
  EXPECT_EQ(out[50].fix.t, 0.0);
}

// ---- dropout and outliers --------------------------------------------------------------------

TEST(SensorSuite, TheFractionOfLostSamplesIsTheDropoutProbability) {
  const SensorParams p = ParamsFromYaml(
      "  profile: exact\n  seed: 3\n"
      "  ahrs: {dropout: 0.1, heading_noise_deg: 0.1}\n"
      "  dvl: {rate: 100, dropout: 0.2, latency: 0.05}\n"
      "  depth: {rate: 100, dropout: 0.3}\n"
      "  fix: {rate: 100, dropout: 0.4, latency: 0.5}\n");
  constexpr long kN = 20000;
  const std::vector<NavSamples> out = RunSuite(p, kN + 50);  // +50: the last fixes' latency
  long n[4] = {0, 0, 0, 0}, runs_dvl = 0;
  bool prev_dvl = true;
  for (long k = 0; k < kN; ++k) {
    n[0] += out[static_cast<std::size_t>(k)].ahrs.fresh;
    n[1] += out[static_cast<std::size_t>(k + 5)].dvl.fresh;
    n[2] += out[static_cast<std::size_t>(k)].depth.fresh;
    n[3] += out[static_cast<std::size_t>(k + 50)].fix.fresh;
    const bool d = out[static_cast<std::size_t>(k + 5)].dvl.fresh;
    if (!d && prev_dvl) ++runs_dvl;
    prev_dvl = d;
  }
  const double dropout[4] = {0.1, 0.2, 0.3, 0.4};
  const char* names[4] = {"ahrs", "dvl", "depth", "fix"};
  for (int i = 0; i < 4; ++i) {
    const double kept = static_cast<double>(n[i]) / kN;
    EXPECT_NEAR(kept, 1.0 - dropout[i], BinomialBound(dropout[i], kN)) << names[i];
    std::printf("  %-5s dropout %.1f: kept %.4f\n", names[i], dropout[i], kept);
  }
  // Losses are independent from sample to sample: a loss begins after a kept sample with
  // probability (1 − d)·d per sample.
  EXPECT_NEAR(static_cast<double>(runs_dvl) / kN, 0.8 * 0.2, BinomialBound(0.16, kN));
}

TEST(SensorSuite, OutliersOccurAtTheirProbabilityAndHaveTheConfiguredSize) {
  // No noise: a sample is either the truth bit for bit or the truth plus an outlier.
  const SensorParams p = ParamsFromYaml(
      "  profile: exact\n  seed: 11\n"
      "  dvl: {rate: 100, outlier: 0.05, outlier_mps: 0.8}\n"
      "  depth: {rate: 100, outlier: 0.1, outlier_m: 2.5}\n"
      "  fix: {rate: 100, outlier: 0.15, outlier_m: 5}\n");
  constexpr long kN = 20000;
  const SensorData truth = Truth();
  const std::vector<NavSamples> out = RunSuite(p, kN);
  long dvl = 0, depth = 0, depth_up = 0, fix = 0;
  Vec3 dvl_dir = Vec3::Zero(), fix_dir = Vec3::Zero();
  for (long k = 0; k < kN; ++k) {
    const NavSamples& s = out[static_cast<std::size_t>(k)];
    const Vec3 dv = s.dvl.v_b - truth.v_b;
    if (s.dvl.v_b != truth.v_b) {
      ++dvl;
      ASSERT_NEAR(dv.norm(), 0.8, 1e-12) << k;
      dvl_dir += dv / dv.norm();
    }
    const double dz = s.depth.depth - (-truth.p_0G.y());
    if (dz != 0.0) {
      ++depth;
      ASSERT_NEAR(std::abs(dz), 2.5, 1e-12) << k;
      depth_up += dz > 0.0;
    }
    const Vec3 dp = s.fix.p_0G - truth.p_0G;
    if (s.fix.p_0G != truth.p_0G) {
      ++fix;
      ASSERT_NEAR(dp.norm(), 5.0, 1e-12) << k;
      fix_dir += dp / dp.norm();
    }
  }
  EXPECT_NEAR(static_cast<double>(dvl) / kN, 0.05, BinomialBound(0.05, kN));
  EXPECT_NEAR(static_cast<double>(depth) / kN, 0.1, BinomialBound(0.1, kN));
  EXPECT_NEAR(static_cast<double>(fix) / kN, 0.15, BinomialBound(0.15, kN));
  // Random sign, random direction: each component of a uniform unit vector has mean 0, variance 1/3.
  EXPECT_NEAR(static_cast<double>(depth_up) / static_cast<double>(depth), 0.5, BinomialBound(0.5, depth));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dvl_dir[i] / static_cast<double>(dvl), 0.0, 5.0 / std::sqrt(3.0 * static_cast<double>(dvl))) << i;
    EXPECT_NEAR(fix_dir[i] / static_cast<double>(fix), 0.0, 5.0 / std::sqrt(3.0 * static_cast<double>(fix))) << i;
  }
}

/// The delivered samples of two runs that differ only in dropout: each sample delivered by
/// `lossy` must equal, bit for bit, the sample of `full` that describes the same instant.
void ExpectDeliveredSamplesUnshifted(const SensorParams& full, const SensorParams& lossy) {
  constexpr long kN = 4000;
  const std::vector<NavSamples> a = RunSuite(full, kN), b = RunSuite(lossy, kN);
  const char* names[4] = {"ahrs", "dvl", "depth", "fix"};
  long compared[4] = {0, 0, 0, 0}, mismatched[4] = {0, 0, 0, 0}, first[4] = {-1, -1, -1, -1}, lost = 0;
  auto compare = [&](int i, long k, bool x_fresh, bool y_fresh, bool same) {
    lost += x_fresh && !y_fresh;
    if (!y_fresh) return;
    ++compared[i];
    if (x_fresh && same) return;
    ++mismatched[i];
    if (first[i] < 0) first[i] = k;
  };
  for (long k = 0; k < kN; ++k) {
    const NavSamples& x = a[static_cast<std::size_t>(k)];
    const NavSamples& y = b[static_cast<std::size_t>(k)];
    compare(0, k, x.ahrs.fresh, y.ahrs.fresh, SameBits(x.ahrs, y.ahrs));
    compare(1, k, x.dvl.fresh, y.dvl.fresh, SameBits(x.dvl, y.dvl));
    compare(2, k, x.depth.fresh, y.depth.fresh, SameBits(x.depth, y.depth));
    compare(3, k, x.fix.fresh, y.fix.fresh, SameBits(x.fix, y.fix));
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(compared[i], 100) << names[i];
    EXPECT_EQ(mismatched[i], 0) << names[i] << ": " << mismatched[i] << " of " << compared[i]
                                << " delivered samples differ, the first at tick " << first[i];
  }
  EXPECT_GT(lost, 100);  // the runs really differ in dropout
}

SensorParams NoisyAtVehicleRate(double dropout) {
  SensorParams p = SensorParams::Profile(SensorProfile::kMemsNav);
  p.seed = 21;
  p.dvl.rate = p.depth.rate = p.fix.rate = 100.0;
  p.ahrs.dropout = p.dvl.dropout = p.depth.dropout = p.fix.dropout = dropout;
  p.dvl.bias_walk_mps = 0.001;
  p.depth.bias_walk_m = 0.001;
  return p;
}

TEST(SensorSuite, ALostSampleDoesNotShiftTheLaterNoiseOfItsSensor) {
  // Two dropout probabilities: the samples both runs deliver are the same numbers.
  ExpectDeliveredSamplesUnshifted(NoisyAtVehicleRate(0.1), NoisyAtVehicleRate(0.4));
}

TEST(SensorSuite, TurningDropoutOnDoesNotShiftTheNoiseOfTheDeliveredSamples) {
  // Against no dropout at all: what is delivered with dropout is what would have been measured.
  ExpectDeliveredSamplesUnshifted(NoisyAtVehicleRate(0.0), NoisyAtVehicleRate(0.3));
}

// ---- bias random walk ------------------------------------------------------------------------

/// Checks that `x` (zero-mean draws, one per seed and component) has variance `var`: n·S/var is
/// chi-square with n degrees of freedom; by Wilson–Hilferty (S/var)^(1/3) is normal with mean
/// 1 − 2/(9n) and variance 2/(9n), so the bound is 5 of those standard deviations.
void ExpectVariance(const std::vector<double>& x, double var, const char* what) {
  const double n = static_cast<double>(x.size());
  double ss = 0.0, sum = 0.0;
  for (double v : x) {
    ss += v * v;
    sum += v;
  }
  const double ratio = ss / n / var;
  const double c = 2.0 / (9.0 * n);
  EXPECT_NEAR(std::cbrt(ratio), 1.0 - c, 5.0 * std::sqrt(c)) << what << ": variance ratio " << ratio;
  EXPECT_NEAR(sum / n, 0.0, 5.0 * std::sqrt(var / n)) << what;
  std::printf("  %-22s variance / (walk^2 T) = %.4f  (n = %.0f, 5-sigma band about ±%.3f)\n", what, ratio, n,
              15.0 * std::sqrt(c));
}

TEST(SensorSuite, ABiasRandomWalkGrowsItsVarianceAsWalkSquaredTimesTime) {
  // Noise-free sensors whose bias walks: over many seeds, the bias after T has variance walk²·T
  // for each sensor at its own rate (AHRS 100 Hz, DVL 5 Hz, depth 10 Hz), at T = 2 s and 10 s.
  SensorParams p = ParamsFromYaml(
      "  profile: exact\n"
      "  ahrs: {heading_bias_walk_deg: 0.05, gyro_bias_walk_deg_s: 0.02}\n"
      "  dvl: {bias_walk_mps: 0.003}\n"
      "  depth: {bias_walk_m: 0.01}\n");
  const double w_heading = 0.05 * kDeg, w_gyro = 0.02 * kDeg, w_dvl = 0.003, w_depth = 0.01;
  SensorData truth = Truth();
  truth.w_b = Vec3::Zero();
  truth.v_b = Vec3::Zero();
  constexpr int kSeeds = 2000;
  constexpr long kTicks[2] = {200, 1000};  // after these many ticks every sensor has measured 2 s / 10 s
  std::vector<double> heading[2], gyro[2], dvl[2], depth[2];
  for (int seed = 1; seed <= kSeeds; ++seed) {
    p.seed = seed;
    SensorSuite suite(p, kPeriod);
    NavSamples s, last;
    int stage = 0;
    for (long k = 0; k < kTicks[1]; ++k) {
      suite.Sample(k, TickTime(k), truth, s);
      if (s.ahrs.fresh) last.ahrs = s.ahrs;
      if (s.dvl.fresh) last.dvl = s.dvl;
      if (s.depth.fresh) last.depth = s.depth;
      if (k + 1 == kTicks[stage]) {
        heading[stage].push_back(last.ahrs.heading - truth.heading);
        depth[stage].push_back(last.depth.depth + truth.p_0G.y());
        for (int i = 0; i < 3; ++i) {
          gyro[stage].push_back(last.ahrs.gyro[i]);
          dvl[stage].push_back(last.dvl.v_b[i]);
        }
        ++stage;
      }
    }
  }
  for (int stage = 0; stage < 2; ++stage) {
    const double T = stage == 0 ? 2.0 : 10.0;
    SCOPED_TRACE(T);
    ExpectVariance(heading[stage], w_heading * w_heading * T,
                   stage == 0 ? "heading bias, T=2 s" : "heading bias, T=10 s");
    ExpectVariance(gyro[stage], w_gyro * w_gyro * T, stage == 0 ? "gyro bias, T=2 s" : "gyro bias, T=10 s");
    ExpectVariance(dvl[stage], w_dvl * w_dvl * T, stage == 0 ? "DVL bias, T=2 s" : "DVL bias, T=10 s");
    ExpectVariance(depth[stage], w_depth * w_depth * T, stage == 0 ? "depth bias, T=2 s" : "depth bias, T=10 s");
  }
}

// ---- random streams --------------------------------------------------------------------------

TEST(SensorSuite, ChangingOneSensorLeavesTheOthersSamplesUntouched) {
  SensorParams a = SensorParams::Profile(SensorProfile::kMemsNav);
  a.seed = 5;
  SensorParams b = a;
  b.dvl.noise_mps = 0.05;
  b.dvl.outlier = 0.2;
  b.dvl.outlier_mps = 1.0;
  b.dvl.dropout = 0.3;
  b.dvl.bias_walk_mps = 0.01;
  SensorParams c = a;  // the fixes changed instead
  c.fix.noise_m = 1.0;
  c.fix.outlier = 0.5;
  c.fix.dropout = 0.0;
  constexpr long kN = 3000;
  const auto ra = RunSuite(a, kN, TimeTruth), rb = RunSuite(b, kN, TimeTruth), rc = RunSuite(c, kN, TimeTruth);
  long dvl_differs = 0;
  for (long k = 0; k < kN; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_TRUE(SameBits(ra[i].ahrs, rb[i].ahrs)) << k;
    ASSERT_TRUE(SameBits(ra[i].depth, rb[i].depth)) << k;
    ASSERT_TRUE(SameBits(ra[i].fix, rb[i].fix)) << k;
    ASSERT_TRUE(SameBits(ra[i].ahrs, rc[i].ahrs)) << k;
    ASSERT_TRUE(SameBits(ra[i].dvl, rc[i].dvl)) << k;
    ASSERT_TRUE(SameBits(ra[i].depth, rc[i].depth)) << k;
    dvl_differs += !SameBits(ra[i].dvl, rb[i].dvl);
  }
  EXPECT_GT(dvl_differs, 100);  // the change did reach the DVL
}

TEST(SensorSuite, TheSameSeedGivesTheSameSamplesAndAnotherSeedOthers) {
  SensorParams p = SensorParams::Profile(SensorProfile::kMemsNav);
  p.seed = 7;
  p.dvl.outlier = 0.05;
  p.dvl.outlier_mps = 0.5;
  p.depth.dropout = 0.1;
  p.ahrs.latency = 0.02;
  SensorParams other = p;
  other.seed = 8;
  constexpr long kN = 3000;
  const auto r1 = RunSuite(p, kN, TimeTruth), r2 = RunSuite(p, kN, TimeTruth), r3 = RunSuite(other, kN, TimeTruth);
  long gyro = 0, gyro_differ = 0, fix = 0, fix_differ = 0, heading = 0, heading_differ = 0;
  for (long k = 0; k < kN; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_TRUE(SameBits(r1[i].ahrs, r2[i].ahrs) && SameBits(r1[i].dvl, r2[i].dvl) &&
                SameBits(r1[i].depth, r2[i].depth) && SameBits(r1[i].fix, r2[i].fix))
        << k;
    if (r1[i].ahrs.fresh && r3[i].ahrs.fresh) {
      ++gyro;
      gyro_differ += r1[i].ahrs.gyro.x() != r3[i].ahrs.gyro.x() && r1[i].ahrs.gyro.z() != r3[i].ahrs.gyro.z();
      ++heading;
      heading_differ += r1[i].ahrs.heading != r3[i].ahrs.heading;
    }
    if (r1[i].fix.fresh && r3[i].fix.fresh) {
      ++fix;
      fix_differ += r1[i].fix.p_0G.x() != r3[i].fix.p_0G.x();
    }
  }
  // Continuous values never coincide; the heading is quantised to 0.01° under 0.5° noise, where
  // two independent samples coincide with probability about 0.01/(0.5·2√π) ≈ 0.6 %.
  EXPECT_EQ(gyro_differ, gyro);
  EXPECT_EQ(fix_differ, fix);
  EXPECT_GT(heading_differ, 0.95 * static_cast<double>(heading));
  EXPECT_GT(gyro, 2000);
  EXPECT_GT(fix, 20);
  // The sensor seed is its own: the environment's seed does not enter.
  const SensorParams from_file = LoadScenarioText("environment: {seed: 99}\nsensors: {seed: 7}\n", "x", {}).sensors;
  EXPECT_EQ(from_file.seed, 7);
}

TEST(SensorSuite, TheGaussianSourceFollowsTheNormalLaw) {
  // Kolmogorov–Smirnov against Phi(x) = erfc(-x/sqrt 2)/2: at significance 1e-6 the critical
  // distance is sqrt(-ln(0.5e-6)/2)/sqrt(N) = 2.69/sqrt(N).
  GaussianSource g(2024);
  constexpr int kN = 200000;
  std::vector<double> x(kN);
  for (double& v : x) v = g.Next();
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double phi = 0.5 * std::erfc(-x[i] / std::sqrt(2.0));
    d = std::max({d, std::abs(phi - static_cast<double>(i) / kN), std::abs(static_cast<double>(i + 1) / kN - phi)});
  }
  EXPECT_LT(d, 2.69 / std::sqrt(static_cast<double>(kN)));
  // Tails: |x| > 3 has probability 0.0026998; 5 binomial standard errors.
  const double p3 = 0.0026997960632601866;
  const auto tails = std::count_if(x.begin(), x.end(), [](double v) { return std::abs(v) > 3.0; });
  EXPECT_NEAR(static_cast<double>(tails) / kN, p3, 5.0 * std::sqrt(p3 * (1 - p3) / kN));
}

TEST(SensorSuite, TheGaussianSourceIsThePolarMethodOnTheStandardEnginesRawOutput) {
  // The engine: the C++ standard fixes the 10000th output of a default-seeded mt19937_64.
  std::mt19937_64 standard;
  standard.discard(9999);
  EXPECT_EQ(standard(), 9981545732273789042ULL);
  // The transform, written out independently from the documentation: 53-bit symmetric uniforms,
  // rejection outside the unit disc, both coordinates of each accepted point used in turn.
  std::mt19937_64 e(77);
  auto uniform = [&e] { return (2.0 * static_cast<double>(e() >> 11) + 1.0) / 9007199254740992.0 - 1.0; };
  GaussianSource g(77);
  for (int n = 0; n < 2000; ++n) {
    double u, v, s;
    do {
      u = uniform();
      v = uniform();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    const double a = u * f, b = v * f;
    const double ga = g.Next(), gb = g.Next();
    ASSERT_EQ(std::memcmp(&a, &ga, sizeof a), 0) << n;
    ASSERT_EQ(std::memcmp(&b, &gb, sizeof b), 0) << n;
  }
}

TEST(SensorSuite, TheGaussianSourcesUniformsAreSymmetricOpenAndUniform) {
  GaussianSource g(5);
  constexpr int kN = 100000;
  double sum = 0.0, sq = 0.0;
  for (int n = 0; n < kN; ++n) {
    const double u = g.NextSymmetricUniform();
    ASSERT_GT(u, -1.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
    const double v = g.NextUniform();
    ASSERT_GT(v, 0.0);
    ASSERT_LT(v, 1.0);
  }
  // Uniform on (−1, 1): mean 0 (SE sqrt(1/3N)), mean square 1/3 (variance of u² is 4/45).
  EXPECT_NEAR(sum / kN, 0.0, 5.0 * std::sqrt(1.0 / (3.0 * kN)));
  EXPECT_NEAR(sq / kN, 1.0 / 3.0, 5.0 * std::sqrt(4.0 / 45.0 / kN));
}

// ---- the encoders ----------------------------------------------------------------------------

TEST(SensorSuite, EncoderNoiseHasTheConfiguredSigmaAndTouchesOnlyTheJointAngles) {
  const SensorParams p = ParamsFromYaml("  seed: 4\n  encoders: {noise_deg: 0.05}\n");
  ASSERT_EQ(p.encoders.noise, 0.05 * kDeg);
  SensorSuite suite(p, kPeriod);
  const SensorData truth = Truth();
  constexpr int kN = 40000;
  std::vector<double> err[3];
  for (int n = 0; n < kN; ++n) {
    SensorData d = truth;
    suite.ApplyDrive(d);
    for (int k = 0; k < 3; ++k) err[k].push_back(d.theta[k] - truth.theta[k]);
    SensorData expected = truth;
    expected.theta = d.theta;
    ASSERT_TRUE(SameBits(d, expected)) << "only theta may change, sample " << n;
  }
  const double sigma = 0.05 * kDeg;
  for (int k = 0; k < 3; ++k) {
    const Moments m = MeanAndSd(err[k]);
    EXPECT_NEAR(m.mean, 0.0, 5.0 * sigma / std::sqrt(kN)) << k;
    EXPECT_NEAR(m.sd, sigma, 5.0 * sigma / std::sqrt(2.0 * (kN - 1))) << k;
  }
  // The three joints are independent of each other.
  const Moments m0 = MeanAndSd(err[0]), m1 = MeanAndSd(err[1]);
  double cross = 0.0;
  for (int n = 0; n < kN; ++n) cross += (err[0][n] - m0.mean) * (err[1][n] - m1.mean);
  EXPECT_LT(std::abs(cross / ((kN - 1) * m0.sd * m1.sd)), 5.0 / std::sqrt(kN));
}

TEST(SensorSuite, EncoderAnglesAreRoundedToTheNearestMultipleOfTheResolution) {
  const double res = DegToRad(0.1);
  for (double noise : {0.0, DegToRad(0.3)}) {
    SensorParams p;
    p.encoders.resolution = res;
    p.encoders.noise = noise;
    SensorSuite suite(p, kPeriod);
    std::mt19937_64 pick(5);
    for (int n = 0; n < 2000; ++n) {
      SensorData d = Truth();
      d.theta = Vec3(static_cast<double>(pick() % 20000) * 1e-3 - 10.0, static_cast<double>(pick() % 7) * res,
                     -static_cast<double>(pick() % 7) * res + 0.5 * res + 1e-9);
      const Vec3 before = d.theta;
      suite.ApplyDrive(d);
      for (int k = 0; k < 3; ++k) {
        const double steps = d.theta[k] / res;
        EXPECT_NEAR(steps, std::round(steps), 1e-9) << d.theta[k];
        if (noise == 0.0) {
          // The nearest multiple: within half a step (and x.5 + 1e-9 steps goes up).
          EXPECT_LE(std::abs(d.theta[k] - before[k]), 0.5 * res * (1.0 + 1e-12));
        }
      }
      if (noise == 0.0) {
        EXPECT_NEAR(d.theta[2], before[2] - 1e-9 + 0.5 * res, 1e-12);
      }
      EXPECT_EQ(d.theta_rate, Truth().theta_rate);  // the joint rates never change
    }
  }
}

TEST(SensorSuite, WithoutEncoderFiguresTheDriveDataPassThroughBitForBit) {
  SensorData d = Truth();
  d.theta = Vec3(-0.0, 1e-300, 3.0000000000000004);
  d.heading = -kPi;  // values that a WrapPi or a rounding would change
  d.motor_current.x() = std::nan("");
  const SensorData before = d;
  // Neither the ideal default nor a navigation profile touches the encoders.
  for (SensorProfile prof : {SensorProfile::kIdeal, SensorProfile::kExact, SensorProfile::kMemsNav}) {
    SensorSuite suite(SensorParams::Profile(prof), kPeriod);
    EXPECT_EQ(suite.ideal(), prof == SensorProfile::kIdeal);
    for (int n = 0; n < 10; ++n) suite.ApplyDrive(d);
    EXPECT_TRUE(SameBits(d, before)) << static_cast<int>(prof);
  }
  // The scenario default is the ideal profile.
  EXPECT_TRUE(SensorSuite(LoadScenarioText("name: x\n", "x.yaml", {}).sensors, kPeriod).ideal());
}

TEST(SensorSuite, EncoderNoiseComesFromItsOwnStream) {
  // Encoders at the servo rate must not shift the navigation sensors' noise, nor the reverse.
  SensorParams a = SensorParams::Profile(SensorProfile::kMemsNav);
  a.encoders.noise = DegToRad(0.01);
  SensorSuite with(a, kPeriod), without(SensorParams::Profile(SensorProfile::kMemsNav), kPeriod);
  SensorParams b = a;
  b.ahrs.heading_noise = DegToRad(2.0);
  SensorSuite other_nav(b, kPeriod);
  NavSamples s1, s2, s3;
  for (long k = 0; k < 500; ++k) {
    SensorData d1 = Truth(), d3 = Truth();
    for (int servo = 0; servo < 5; ++servo) {
      with.ApplyDrive(d1);
      other_nav.ApplyDrive(d3);
    }
    ASSERT_TRUE(SameBits(d1, d3)) << k;
    with.Sample(k, TickTime(k), Truth(), s1);
    without.Sample(k, TickTime(k), Truth(), s2);
    other_nav.Sample(k, TickTime(k), Truth(), s3);
    ASSERT_TRUE(SameBits(s1.ahrs, s2.ahrs) && SameBits(s1.fix, s2.fix) && SameBits(s1.dvl, s2.dvl)) << k;
  }
}

// ---- profiles and key plumbing ---------------------------------------------------------------

TEST(SensorProfiles, TheMemsNavProfileFromYamlEqualsTheProfileInCode) {
  const SensorParams loaded = ParamsFromYaml("  profile: mems_nav\n");
  const SensorParams code = SensorParams::Profile(SensorProfile::kMemsNav);
  EXPECT_EQ(loaded.profile, SensorProfile::kMemsNav);
  EXPECT_TRUE(DifferingKeys(loaded, code).empty()) << ::testing::PrintToString(DifferingKeys(loaded, code));
  // The profile sets navigation figures, and no error-free profile is mistaken for it.
  EXPECT_FALSE(DifferingKeys(code, SensorParams::Profile(SensorProfile::kExact)).empty());
  EXPECT_GT(code.ahrs.heading_noise, 0.0);
  EXPECT_GT(code.fix.latency, 0.0);
  // `ideal` and `exact` differ only in the profile itself: exact has no error either.
  EXPECT_EQ(DifferingKeys(SensorParams::Profile(SensorProfile::kExact), SensorParams{}),
            std::vector<std::string>{"sensors.profile"});
  EXPECT_TRUE(DifferingKeys(SensorParams::Profile(SensorProfile::kIdeal), SensorParams{}).empty());
  // The profile keeps the seed and the encoders.
  SensorParams p;
  p.seed = 33;
  p.encoders.resolution = DegToRad(0.02);
  p.ApplyProfile(SensorProfile::kMemsNav);
  EXPECT_EQ(p.seed, 33);
  EXPECT_EQ(p.encoders.resolution, DegToRad(0.02));
  const SensorParams q = ParamsFromYaml("  seed: 33\n  profile: mems_nav\n  encoders: {resolution_deg: 0.02}\n");
  EXPECT_TRUE(DifferingKeys(p, q).empty()) << ::testing::PrintToString(DifferingKeys(p, q));
}

TEST(SensorProfiles, AKeyNextToTheProfileOverridesOnlyItsFigure) {
  const SensorParams code = SensorParams::Profile(SensorProfile::kMemsNav);
  for (const std::string yaml : {"  profile: mems_nav\n  ahrs: {heading_noise_deg: 1.0}\n",
                                 // the profile is applied before the other keys whatever their order in the file
                                 "  ahrs: {heading_noise_deg: 1.0}\n  profile: mems_nav\n"}) {
    SCOPED_TRACE(yaml);
    const SensorParams p = ParamsFromYaml(yaml);
    EXPECT_EQ(DifferingKeys(p, code), std::vector<std::string>{"sensors.ahrs.heading_noise_deg"});
    EXPECT_EQ(p.ahrs.heading_noise, DegToRad(1.0));
  }
  // The same through --set, on its own or on top of a file.
  const SensorParams by_set = LoadScenarioText("name: x\n", "x", {"sensors.profile=mems_nav"}).sensors;
  EXPECT_TRUE(DifferingKeys(by_set, code).empty()) << ::testing::PrintToString(DifferingKeys(by_set, code));
  const SensorParams set_on_file =
      LoadScenarioText("sensors:\n  profile: exact\n  fix: {latency: 1.0}\n", "x", {"sensors.profile=mems_nav"})
          .sensors;
  EXPECT_EQ(DifferingKeys(set_on_file, code), std::vector<std::string>{"sensors.fix.latency"});
  EXPECT_EQ(set_on_file.fix.latency, 1.0);
  const SensorParams two_sets =
      LoadScenarioText("name: x\n", "x", {"sensors.dvl.noise_mps=0.05", "sensors.profile=mems_nav"}).sensors;
  EXPECT_EQ(DifferingKeys(two_sets, code), std::vector<std::string>{"sensors.dvl.noise_mps"});
}

TEST(SensorProfiles, TheResolvedFileReloadsToIdenticalParamsAndEveryKeyIsListed) {
  const ScenarioParams p = LoadScenarioText(
      "sensors:\n  profile: mems_nav\n  seed: 12\n"
      "  ahrs: {heading_noise_deg: 0.3, gyro_bias_deg_s: [0.1, -0.2, 0.3], latency: 0.02}\n"
      "  dvl: {outlier: 0.01, outlier_mps: 0.3, bias_mps: [0.001, 0.002, -0.003]}\n"
      "  depth: {bias_m: -0.1, outlier: 0.001, outlier_m: 1}\n"
      "  encoders: {noise_deg: 0.02, resolution_deg: 0.01}\n",
      "x", {});
  const std::string resolved = WriteResolvedYaml(p);
  EXPECT_NE(resolved.find("\nsensors:\n  profile: mems_nav\n"), std::string::npos) << resolved;
  const SensorParams back = LoadScenarioText(resolved, "resolved", {}).sensors;
  EXPECT_TRUE(DifferingKeys(back, p.sensors).empty()) << ::testing::PrintToString(DifferingKeys(back, p.sensors));
  const auto ra = RunSuite(p.sensors, 500, TimeTruth), rb = RunSuite(back, 500, TimeTruth);
  for (std::size_t k = 0; k < ra.size(); ++k) {
    ASSERT_TRUE(SameBits(ra[k].ahrs, rb[k].ahrs) && SameBits(ra[k].dvl, rb[k].dvl) && SameBits(ra[k].fix, rb[k].fix))
        << k;
  }
  // Every key of the block is in the key reference (docs/scenario.md) and settable by --set.
  const std::string keys = ScenarioKeyReference();
  for (const auto& [key, value] : Flat(p.sensors)) {
    const std::string base = key.substr(0, key.find('['));
    EXPECT_NE(keys.find("| `" + base + "` |"), std::string::npos) << base;
  }
  EXPECT_EQ(LoadScenarioText("name: x\n", "x", {"sensors.depth.resolution_m=0.002"}).sensors.depth.resolution_m, 0.002);
}

// ---- bad input -------------------------------------------------------------------------------

std::string LoadError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)LoadScenarioText(yaml, "s.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// Loads and builds (the rate, latency and profile checks belong to ScenarioModel::Build).
std::string BuildError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)LoadAndBuildScenarioText(yaml, "s.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_MESSAGE(message, fragment) EXPECT_NE((message).find(fragment), std::string::npos) << (message)

TEST(SensorConfig, BadValuesAreRefusedByTheLoaderWithFileLineAndKey) {
  EXPECT_MESSAGE(LoadError("sensors:\n  ahrs:\n    roll_noise_deg: -0.5\n"),
                 "s.yaml:3:21: sensors.ahrs.roll_noise_deg = -0.5: in [0, 90] deg");
  EXPECT_MESSAGE(LoadError("sensors:\n  dvl:\n    noise_mps: -0.01\n"),
                 "s.yaml:3:16: sensors.dvl.noise_mps = -0.01: in [0, 10] m/s");
  EXPECT_MESSAGE(LoadError("sensors:\n  depth:\n    rate: 0\n"),
                 "s.yaml:3:11: sensors.depth.rate = 0: in (0, 10000] Hz");
  EXPECT_MESSAGE(LoadError("sensors:\n  ahrs:\n    gyro_noise_deg_s: .nan\n"),
                 "s.yaml:3:23: sensors.ahrs.gyro_noise_deg_s = .nan: a finite number");
  EXPECT_MESSAGE(LoadError("sensors:\n  profile: mems\n"),
                 "s.yaml:2:12: sensors.profile = mems: one of: ideal, exact, mems_nav");
  EXPECT_MESSAGE(LoadError("sensors:\n  fix:\n    dropout: 1\n"), "sensors.fix.dropout = 1: in [0, 1)");
  EXPECT_MESSAGE(LoadError("sensors:\n  dvl:\n    bias_mps: [1, 2]\n"), "a sequence of 3 numbers");
  EXPECT_MESSAGE(LoadError("sensors:\n  ahrs:\n    heading_nois_deg: 1\n"), "did you mean 'heading_noise_deg'");
  // The old flat keys are gone.
  EXPECT_MESSAGE(LoadError("sensors:\n  heading_noise_deg: 1\n"), "s.yaml:2:3: sensors.heading_noise_deg");
  EXPECT_MESSAGE(LoadError("name: x\n", {"sensors.encoders.resolution_deg=-0.1"}),
                 "sensors.encoders.resolution_deg = -0.1");
  EXPECT_MESSAGE(LoadError("name: x\n", {"sensors.profile=perfect"}),
                 "sensors.profile = perfect: one of: ideal, exact, mems_nav");
}

TEST(SensorConfig, RatesAndLatenciesMustFitTheVehicleLoop) {
  const std::string head = "simulation:\n  vehicle_rate: 100\nsensors:\n  profile: exact\n";
  EXPECT_MESSAGE(BuildError(head + "  ahrs:\n    rate: 200\n"),
                 "s.yaml:6:11: sensors.ahrs.rate = 200: at most simulation.vehicle_rate = 100 Hz");
  EXPECT_MESSAGE(BuildError(head + "  dvl:\n    rate: 30\n"),
                 "s.yaml:6:11: sensors.dvl.rate = 30: a whole fraction of simulation.vehicle_rate = 100 Hz");
  EXPECT_MESSAGE(BuildError(head + "  fix:\n    latency: 0.005\n"),
                 "s.yaml:6:14: sensors.fix.latency = 0.005: a whole number of vehicle periods (1/100 s)");
  EXPECT_MESSAGE(BuildError(head + "  depth:\n    latency: 0.125\n"), "sensors.depth.latency = 0.125");
  // Allowed: a rate equal to the vehicle rate, a whole fraction of it, and whole-period latencies.
  EXPECT_EQ(BuildError(head + "  ahrs: {rate: 100, latency: 0.01}\n  dvl: {rate: 4, latency: 0.25}\n"
                              "  depth: {rate: 50}\n  fix: {rate: 0.5, latency: 2}\n"),
            "");
  // The vehicle rate is the reference: 200 Hz AHRS is fine with a 200 Hz vehicle loop.
  EXPECT_EQ(BuildError("simulation:\n  vehicle_rate: 200\nsensors:\n  profile: exact\n  ahrs: {rate: 200}\n"), "");
  EXPECT_MESSAGE(BuildError("name: x\n", {"sensors.profile=exact", "sensors.depth.rate=1000"}),
                 "sensors.depth.rate = 1000: at most simulation.vehicle_rate = 100 Hz");
}

TEST(SensorConfig, NavigationFiguresWithTheIdealProfileAreRefused) {
  EXPECT_MESSAGE(BuildError("sensors:\n  dvl:\n    noise_mps: 0.01\n"),
                 "s.yaml:3:16: sensors.dvl.noise_mps = (set): not used with sensors.profile = ideal");
  EXPECT_MESSAGE(BuildError("sensors:\n  profile: ideal\n  fix:\n    latency: 0.5\n"), "sensors.fix.latency = (set)");
  // Not refused: the same figure with a modelled profile, and encoders with the ideal one.
  EXPECT_EQ(BuildError("sensors:\n  profile: exact\n  dvl:\n    noise_mps: 0.01\n"), "");
  EXPECT_EQ(BuildError("sensors:\n  encoders: {noise_deg: 0.01, resolution_deg: 0.01}\n  seed: 4\n"), "");
}

TEST(SensorConfig, ScenarioBuildRefusesValuesSetFromCode) {
  ScenarioParams p;
  p.sensors.ApplyProfile(SensorProfile::kMemsNav);
  p.sensors.ahrs.roll_noise = -0.01;
  p.sensors.ahrs.pitch_bias = std::nan("");
  p.sensors.ahrs.gyro_bias_deg_s.y() = 2000.0;
  p.sensors.dvl.rate = 0.0;
  p.sensors.depth.rate = 30.0;
  p.sensors.fix.latency = 0.005;
  p.sensors.seed = -1;
  try {
    (void)ScenarioModel::Build(p, "code");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    std::vector<std::string> keys;
    for (const Violation& v : e.violations()) keys.push_back(v.key);
    for (const char* k :
         {"sensors.ahrs.roll_noise_deg", "sensors.ahrs.pitch_bias_deg", "sensors.ahrs.gyro_bias_deg_s[1]",
          "sensors.dvl.rate", "sensors.depth.rate", "sensors.fix.latency", "sensors.seed"}) {
      EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k << "\n" << e.what();
    }
    EXPECT_EQ(keys.size(), 7u) << e.what();
  }
  // The defaults and every profile build.
  EXPECT_NO_THROW((void)ScenarioModel::Build(ScenarioParams{}, "code"));
  for (SensorProfile prof : {SensorProfile::kIdeal, SensorProfile::kExact, SensorProfile::kMemsNav}) {
    ScenarioParams q;
    q.sensors.ApplyProfile(prof);
    EXPECT_NO_THROW((void)ScenarioModel::Build(q, "code")) << static_cast<int>(prof);
  }
  // CheckSensorParams on its own, against another vehicle rate.
  std::vector<Violation> out;
  SensorParams s = SensorParams::Profile(SensorProfile::kExact);
  s.ahrs.rate = 50.0;
  CheckSensorParams(s, 50.0, out);
  EXPECT_TRUE(out.empty());
  CheckSensorParams(s, 40.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].key, "sensors.ahrs.rate");
}

}  // namespace
}  // namespace swan

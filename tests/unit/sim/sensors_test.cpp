// The `sensors` block: statistics of the noise and bias against the configured values, the
// Gaussian generator against the normal law and the polar method, pass-through, determinism,
// wrapping, quantisation, validation and the key plumbing (YAML, --set, resolved file, key list).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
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

/// Sensor data away from every wrap-around, with values that are no multiples of anything.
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

SensorParams ParamsFromYaml(const std::string& sensors_block) {
  return LoadScenarioText("sensors:\n" + sensors_block, "sensors_test.yaml", {}).sensors;
}

// ---- statistics ------------------------------------------------------------------------------

struct Channel {
  const char* name;
  double SensorData::*scalar;  // or
  Vec3 SensorData::*vec;
  int index;
  double bias;   // expected, in the SensorData unit
  double sigma;  // expected
};

TEST(Sensors, SampleMeanAndSpreadMatchTheConfiguredBiasAndSigmaOnEveryChannel) {
  // Values as written in the file (degrees, deg/s); the expectations are converted by hand here.
  const SensorParams p = ParamsFromYaml(
      "  seed: 42\n"
      "  heading_noise_deg: 2\n  pitch_noise_deg: 0.5\n  roll_noise_deg: 1\n"
      "  heading_bias_deg: 3\n  pitch_bias_deg: -1\n  roll_bias_deg: 0.25\n"
      "  rate_noise_deg_s: 0.3\n  rate_bias_deg_s: [0.1, -0.2, 0.4]\n"
      "  encoder_noise_deg: 0.05\n"
      "  position_noise_m: 0.7\n  velocity_noise_mps: 0.02\n");
  const double deg = kPi / 180.0;
  const std::vector<Channel> channels{
      {"heading", &SensorData::heading, nullptr, 0, 3 * deg, 2 * deg},
      {"pitch", &SensorData::pitch, nullptr, 0, -1 * deg, 0.5 * deg},
      {"roll", &SensorData::roll, nullptr, 0, 0.25 * deg, 1 * deg},
      {"p", nullptr, &SensorData::w_b, 0, 0.1 * deg, 0.3 * deg},
      {"q", nullptr, &SensorData::w_b, 1, -0.2 * deg, 0.3 * deg},
      {"r", nullptr, &SensorData::w_b, 2, 0.4 * deg, 0.3 * deg},
      {"theta1", nullptr, &SensorData::theta, 0, 0.0, 0.05 * deg},
      {"theta2", nullptr, &SensorData::theta, 1, 0.0, 0.05 * deg},
      {"theta3", nullptr, &SensorData::theta, 2, 0.0, 0.05 * deg},
      {"x", nullptr, &SensorData::p_0G, 0, 0.0, 0.7},
      {"y", nullptr, &SensorData::p_0G, 1, 0.0, 0.7},
      {"z", nullptr, &SensorData::p_0G, 2, 0.0, 0.7},
      {"u", nullptr, &SensorData::v_b, 0, 0.0, 0.02},
      {"v", nullptr, &SensorData::v_b, 1, 0.0, 0.02},
      {"w", nullptr, &SensorData::v_b, 2, 0.0, 0.02},
  };
  const auto value = [](const SensorData& d, const Channel& c) {
    return c.scalar != nullptr ? d.*c.scalar : (d.*c.vec)[c.index];
  };

  SensorModel model(p);
  const SensorData truth = Truth();
  constexpr int kN = 40000;
  std::vector<std::vector<double>> err(channels.size(), std::vector<double>(kN));
  for (int n = 0; n < kN; ++n) {
    SensorData d = truth;
    model.Apply(d);
    for (std::size_t c = 0; c < channels.size(); ++c) err[c][n] = value(d, channels[c]) - value(truth, channels[c]);
    // Channels without a disturbance pass through untouched.
    EXPECT_EQ(d.theta_rate, truth.theta_rate);
    EXPECT_EQ(d.motor_current, truth.motor_current);
    EXPECT_EQ(d.prop_speed, truth.prop_speed);
    EXPECT_EQ(d.t, truth.t);
  }

  // Bounds: 5 standard errors. Mean: sigma/sqrt(N). Sample standard deviation of a normal sample:
  // sigma/sqrt(2(N-1)). Lag-1 autocorrelation and the correlation of two independent channels:
  // 1/sqrt(N). With 15 channels and 4 statistics the chance that a correct generator fails any
  // bound is below 1e-4.
  const double sqrt_n = std::sqrt(static_cast<double>(kN));
  std::vector<double> mean(channels.size()), sd(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    SCOPED_TRACE(channels[c].name);
    double sum = 0.0;
    for (double e : err[c]) sum += e;
    mean[c] = sum / kN;
    double ss = 0.0, lag = 0.0;
    for (int n = 0; n < kN; ++n) {
      ss += (err[c][n] - mean[c]) * (err[c][n] - mean[c]);
      if (n > 0) lag += (err[c][n] - mean[c]) * (err[c][n - 1] - mean[c]);
    }
    sd[c] = std::sqrt(ss / (kN - 1));
    const double sigma = channels[c].sigma;
    EXPECT_NEAR(mean[c], channels[c].bias, 5.0 * sigma / sqrt_n);
    EXPECT_NEAR(sd[c], sigma, 5.0 * sigma / std::sqrt(2.0 * (kN - 1)));
    EXPECT_LT(std::abs(lag / ss), 5.0 / sqrt_n);
  }
  for (std::size_t c = 1; c < channels.size(); ++c) {
    double cross = 0.0;
    for (int n = 0; n < kN; ++n) cross += (err[c][n] - mean[c]) * (err[c - 1][n] - mean[c - 1]);
    EXPECT_LT(std::abs(cross / ((kN - 1) * sd[c] * sd[c - 1])), 5.0 / sqrt_n)
        << channels[c - 1].name << " vs " << channels[c].name;
  }
}

TEST(Sensors, TheGaussianSourceFollowsTheNormalLaw) {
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

TEST(Sensors, TheGaussianSourceIsThePolarMethodOnTheStandardEnginesRawOutput) {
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

// ---- pass-through and determinism --------------------------------------------------------------

TEST(Sensors, WithEveryValueZeroTheDataPassThroughBitForBit) {
  SensorData d = Truth();
  d.heading = -kPi;  // a value WrapPi would change
  d.pitch = -0.0;
  d.roll = kPi;
  d.motor_current.x() = std::nan("");
  const SensorData before = d;
  SensorModel ideal(SensorParams{});
  EXPECT_FALSE(ideal.active());
  for (int n = 0; n < 10; ++n) ideal.Apply(d);
  EXPECT_TRUE(SameBits(d, before));
  // The scenario default is that ideal model.
  EXPECT_FALSE(SensorModel(LoadScenarioText("name: x\n", "x.yaml", {}).sensors).active());
}

TEST(Sensors, BiasesAndQuantisationDrawNoNumbers) {
  // Extra channels that only add a bias or quantise must not shift the random sequence of the
  // noisy ones (heading is drawn first, theta later in each call).
  SensorParams a;
  a.heading_noise = DegToRad(1.0);
  SensorParams b = a;
  b.pitch_bias = DegToRad(2.0);
  b.rate_bias_deg_s = Vec3(0.1, 0.2, 0.3);
  b.encoder_resolution = DegToRad(0.1);
  SensorModel ma(a), mb(b);
  for (int n = 0; n < 200; ++n) {
    SensorData da = Truth(), db = Truth();
    ma.Apply(da);
    mb.Apply(db);
    ASSERT_EQ(da.heading, db.heading) << n;
    EXPECT_EQ(da.pitch, Truth().pitch);  // untouched where nothing is configured
    EXPECT_EQ(da.theta, Truth().theta);
  }
}

TEST(Sensors, TheSameSeedGivesTheSameSequenceAndAnotherSeedAnotherOne) {
  SensorParams p;
  p.seed = 7;
  p.heading_noise = DegToRad(0.5);
  p.roll_noise = DegToRad(0.5);
  p.rate_noise_deg_s = 0.2;
  p.encoder_noise = DegToRad(0.01);
  p.position_noise_m = 0.1;
  SensorParams other = p;
  other.seed = 8;
  SensorModel m1(p), m2(p), m3(other);
  int differ = 0;
  for (int n = 0; n < 500; ++n) {
    SensorData d1 = Truth(), d2 = Truth(), d3 = Truth();
    m1.Apply(d1);
    m2.Apply(d2);
    m3.Apply(d3);
    ASSERT_TRUE(SameBits(d1, d2)) << n;
    if (d3.heading != d1.heading && d3.p_0G != d1.p_0G && d3.theta != d1.theta) ++differ;
  }
  EXPECT_EQ(differ, 500);
  // The sensor seed is its own: the environment's seed does not enter.
  const SensorParams from_file = LoadScenarioText("environment: {seed: 99}\nsensors: {seed: 7}\n", "x", {}).sensors;
  EXPECT_EQ(from_file.seed, 7);
}

// ---- wrapping and quantisation ---------------------------------------------------------------

TEST(Sensors, HeadingAndRollWrapIntoMinusPiPi) {
  SensorParams p;
  p.heading_bias = DegToRad(2.0);
  p.roll_bias = DegToRad(-3.0);
  SensorModel m(p);
  SensorData d = Truth();
  d.heading = kPi - 0.01;
  d.roll = -kPi + 0.02;
  m.Apply(d);
  EXPECT_NEAR(d.heading, -kPi - 0.01 + DegToRad(2.0), 1e-12);
  EXPECT_NEAR(d.roll, kPi + 0.02 - DegToRad(3.0), 1e-12);

  // Large heading noise around ±pi: always in (-pi, pi], centred on the truth modulo 2 pi.
  SensorParams q;
  q.heading_noise = DegToRad(30.0);
  SensorModel noisy(q);
  constexpr int kN = 20000;
  double sum = 0.0, ss = 0.0;
  for (int n = 0; n < kN; ++n) {
    SensorData x = Truth();
    x.heading = kPi - 0.05;
    noisy.Apply(x);
    ASSERT_GT(x.heading, -kPi);
    ASSERT_LE(x.heading, kPi);
    const double e = WrapPi(x.heading - (kPi - 0.05));
    sum += e;
    ss += e * e;
  }
  const double sigma = DegToRad(30.0);
  EXPECT_NEAR(sum / kN, 0.0, 5.0 * sigma / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(ss / kN), sigma, 5.0 * sigma / std::sqrt(2.0 * kN));
}

TEST(Sensors, APitchPushedPastTheVerticalDescribesTheSameAttitude) {
  for (double sign : {1.0, -1.0}) {
    SensorParams p;
    p.pitch_bias = sign * DegToRad(5.0);
    SensorModel m(p);
    SensorData d = Truth();
    d.pitch = sign * DegToRad(88.0);
    const Mat3 expected = RotationFromEuler({d.heading, sign * DegToRad(93.0), d.roll});
    m.Apply(d);
    EXPECT_NEAR(d.pitch, sign * DegToRad(87.0), 1e-12);
    EXPECT_NEAR(std::abs(WrapPi(d.heading - Truth().heading)), kPi, 1e-12);
    EXPECT_LE(d.heading, kPi);
    EXPECT_GT(d.heading, -kPi);
    EXPECT_LT((RotationFromEuler({d.heading, d.pitch, d.roll}) - expected).norm(), 1e-12);
  }
}

TEST(Sensors, EncoderAnglesAreRoundedToTheNearestMultipleOfTheResolution) {
  const double res = DegToRad(0.1);
  for (double noise : {0.0, DegToRad(0.3)}) {
    SensorParams p;
    p.encoder_resolution = res;
    p.encoder_noise = noise;
    SensorModel m(p);
    std::mt19937_64 pick(5);
    for (int n = 0; n < 2000; ++n) {
      SensorData d = Truth();
      d.theta = Vec3(static_cast<double>(pick() % 20000) * 1e-3 - 10.0, static_cast<double>(pick() % 7) * res,
                     -static_cast<double>(pick() % 7) * res + 0.5 * res + 1e-9);
      const Vec3 before = d.theta;
      m.Apply(d);
      for (int k = 0; k < 3; ++k) {
        const double steps = d.theta[k] / res;
        EXPECT_NEAR(steps, std::round(steps), 1e-9) << d.theta[k];
        if (noise == 0.0) {
          EXPECT_LE(std::abs(d.theta[k] - before[k]), 0.5 * res * (1.0 + 1e-12));
        }
      }
      EXPECT_EQ(d.theta_rate, Truth().theta_rate);  // the joint rates never change
    }
  }
}

// ---- validation and plumbing -----------------------------------------------------------------

std::string LoadError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)LoadScenarioText(yaml, "s.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Sensors, NegativeOrNonFiniteValuesAreRefusedByTheLoader) {
  EXPECT_NE(LoadError("sensors:\n  heading_noise_deg: -0.5\n").find("s.yaml:2:22: sensors.heading_noise_deg = -0.5: in [0, 90] deg"),
            std::string::npos)
      << LoadError("sensors:\n  heading_noise_deg: -0.5\n");
  EXPECT_NE(LoadError("sensors:\n  rate_noise_deg_s: .nan\n").find("sensors.rate_noise_deg_s = .nan: a finite number"),
            std::string::npos);
  EXPECT_NE(LoadError("sensors:\n  position_noise_m: -1\n").find("sensors.position_noise_m = -1"), std::string::npos);
  EXPECT_NE(LoadError("sensors:\n  rate_bias_deg_s: [1, 2]\n").find("a sequence of 3 numbers"), std::string::npos);
  EXPECT_NE(LoadError("sensors:\n  heading_nois_deg: 1\n").find("did you mean 'heading_noise_deg'"), std::string::npos);
  EXPECT_NE(LoadError("name: x\n", {"sensors.encoder_resolution_deg=-0.1"}).find("sensors.encoder_resolution_deg = -0.1"),
            std::string::npos);
}

TEST(Sensors, ScenarioBuildRefusesValuesSetFromCode) {
  ScenarioParams p;
  p.sensors.roll_noise = -0.01;
  p.sensors.pitch_bias = std::nan("");
  p.sensors.rate_bias_deg_s.y() = 2000.0;
  p.sensors.seed = -1;
  try {
    (void)ScenarioModel::Build(p, "code");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    std::vector<std::string> keys;
    for (const Violation& v : e.violations()) keys.push_back(v.key);
    for (const char* k : {"sensors.roll_noise_deg", "sensors.pitch_bias_deg", "sensors.rate_bias_deg_s[1]", "sensors.seed"}) {
      EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k << "\n" << e.what();
    }
    EXPECT_EQ(keys.size(), 4u) << e.what();
  }
  EXPECT_NO_THROW((void)ScenarioModel::Build(ScenarioParams{}, "code"));
}

TEST(Sensors, EveryKeyIsSetByOverrideWrittenToTheResolvedFileAndListed) {
  const std::vector<std::string> sets{
      "sensors.seed=12",           "sensors.heading_noise_deg=0.5",   "sensors.pitch_noise_deg=0.25",
      "sensors.roll_noise_deg=0.75", "sensors.heading_bias_deg=-1",   "sensors.pitch_bias_deg=0.5",
      "sensors.roll_bias_deg=2",   "sensors.rate_noise_deg_s=0.1",    "sensors.rate_bias_deg_s=[0.1, -0.2, 0.3]",
      "sensors.encoder_noise_deg=0.02", "sensors.encoder_resolution_deg=0.01", "sensors.position_noise_m=0.3",
      "sensors.velocity_noise_mps=0.01"};
  const ScenarioParams p = LoadScenarioText("name: x\n", "x", sets);
  const SensorParams& s = p.sensors;
  EXPECT_EQ(s.seed, 12);
  EXPECT_EQ(s.heading_noise, DegToRad(0.5));
  EXPECT_EQ(s.pitch_noise, DegToRad(0.25));
  EXPECT_EQ(s.roll_noise, DegToRad(0.75));
  EXPECT_EQ(s.heading_bias, DegToRad(-1.0));
  EXPECT_EQ(s.pitch_bias, DegToRad(0.5));
  EXPECT_EQ(s.roll_bias, DegToRad(2.0));
  EXPECT_EQ(s.rate_noise_deg_s, 0.1);
  EXPECT_EQ(s.rate_bias_deg_s, Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(s.encoder_noise, DegToRad(0.02));
  EXPECT_EQ(s.encoder_resolution, DegToRad(0.01));
  EXPECT_EQ(s.position_noise_m, 0.3);
  EXPECT_EQ(s.velocity_noise_mps, 0.01);

  const std::string resolved = WriteResolvedYaml(p);
  EXPECT_NE(resolved.find("\nsensors:\n  seed: 12\n"), std::string::npos) << resolved;
  const SensorParams back = LoadScenarioText(resolved, "resolved", {}).sensors;
  SensorData a = Truth(), b = Truth();
  SensorModel ma(s), mb(back);
  ma.Apply(a);
  mb.Apply(b);
  EXPECT_TRUE(SameBits(a, b));
  EXPECT_EQ(back.rate_bias_deg_s, s.rate_bias_deg_s);
  EXPECT_EQ(back.encoder_resolution, s.encoder_resolution);

  const std::string keys = ScenarioKeyReference();
  for (const std::string& set : sets) {
    const std::string key = set.substr(0, set.find('='));
    EXPECT_NE(keys.find("| `" + key + "` |"), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace swan

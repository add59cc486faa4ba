// Sensor disturbances in the closed loop: the paper's path mission with attitude noise, the
// telemetry keeping the true state while the controller sees the corrupted one, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/sim/scenario.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using testing::CollectingSink;
using testing::LoadPreset;

double MetricValue(const RunResult& r, const std::string& name) {
  for (const Metric& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return 0.0;
}

double At(const TelemetryRow& row, Col c) { return row[static_cast<std::size_t>(c)]; }

std::vector<std::string> AttitudeNoise(double deg) {
  const std::string v = std::to_string(deg);
  return {"sensors.heading_noise_deg=" + v, "sensors.pitch_noise_deg=" + v, "sensors.roll_noise_deg=" + v};
}

TEST(SensorsClosedLoop, ThePathMissionCompletesWithModerateAttitudeNoiseAndDegradesWithLargeNoise) {
  const RunResult ideal = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path")), nullptr);
  const RunResult moderate = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", AttitudeNoise(0.5))), nullptr);
  const RunResult large = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", AttitudeNoise(5.0))), nullptr);
  ASSERT_EQ(ideal.status, RunStatus::kCompleted) << ideal.message;
  EXPECT_EQ(moderate.status, RunStatus::kCompleted) << moderate.message;
  for (const char* metric : {"cross_track_rms_m", "cross_track_max_m"}) {
    const double a = MetricValue(ideal, metric), b = MetricValue(moderate, metric), c = MetricValue(large, metric);
    std::printf("[ measured ] fig11_path %s: ideal %.4f, 0.5 deg noise %.4f, 5 deg noise %.4f\n", metric, a, b, c);
    EXPECT_GT(c, a) << metric;
    EXPECT_GT(c, b) << metric;
  }
}

TEST(SensorsClosedLoop, TheTelemetryKeepsTheTrueAttitudeWhileTheControllerSeesTheBiasedOne) {
  // A 15 deg heading bias. (1) Truth: the recorded attitude turns the recorded body velocity into
  // the recorded motion of G (central differences), which a biased heading would miss by
  // |v| sin 15 deg ~ 0.26 m/s. (2) The controller saw the bias: it holds its measured heading
  // on the reference, so the reference runs 15 deg ahead of the true heading compared with the
  // unbiased run.
  const std::vector<std::string> common{"simulation.duration=60", "simulation.record_rate=1000"};
  std::vector<std::string> biased = common;
  biased.push_back("sensors.heading_bias_deg=15");
  biased.push_back("sensors.roll_noise_deg=1");
  CollectingSink with, without;
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig11_path", biased));
  ASSERT_EQ(m.record_every, 1);
  const RunResult r = RunScenario(m, &with);
  (void)RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", common)), &without);
  ASSERT_EQ(r.status, RunStatus::kTimeUp) << r.message;
  ASSERT_EQ(with.rows.size(), without.rows.size());
  const double h = m.params.simulation.numerics.dt;

  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < with.rows.size(); ++i) {
    const TelemetryRow& a = with.rows[i - 1];
    const TelemetryRow& b = with.rows[i];
    const TelemetryRow& c = with.rows[i + 1];
    const Vec3 moved = (Vec3(At(c, Col::kX), At(c, Col::kY), At(c, Col::kZ)) -
                        Vec3(At(a, Col::kX), At(a, Col::kY), At(a, Col::kZ))) / (2.0 * h);
    const Mat3 R = RotationFromEuler({At(b, Col::kHeading), At(b, Col::kPitch), At(b, Col::kRoll)});
    const Vec3 v_0 = R * Vec3(At(b, Col::kU), At(b, Col::kV), At(b, Col::kW));
    worst = std::max(worst, (moved - v_0).norm());
  }
  EXPECT_LT(worst, 1e-4);

  double lead_with = 0.0, lead_without = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < with.rows.size(); ++i) {
    if (At(with.rows[i], Col::kT) < 30.0) continue;
    lead_with += WrapPi(At(with.rows[i], Col::kHeadingRef) - At(with.rows[i], Col::kHeading));
    lead_without += WrapPi(At(without.rows[i], Col::kHeadingRef) - At(without.rows[i], Col::kHeading));
    ++n;
  }
  const double shift_deg = RadToDeg((lead_with - lead_without) / n);
  std::printf("[ measured ] heading reference lead with a 15 deg bias minus without: %.3f deg\n", shift_deg);
  EXPECT_NEAR(shift_deg, 15.0, 1.5);
}

TEST(SensorsClosedLoop, ANoisyRunIsBitwiseRepeatableAndItsSeedMatters) {
  const std::vector<std::string> base{"simulation.duration=5", "sensors.heading_noise_deg=0.5",
                                      "sensors.rate_noise_deg_s=0.5", "sensors.encoder_noise_deg=0.01",
                                      "sensors.position_noise_m=0.05"};
  std::vector<std::string> reseeded = base;
  reseeded.push_back("sensors.seed=2");
  CollectingSink a, b, c, ideal;
  (void)RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", base)), &a);
  (void)RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", base)), &b);
  (void)RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", reseeded)), &c);
  (void)RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", {"simulation.duration=5"})), &ideal);
  ASSERT_GT(a.rows.size(), 10u);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(TelemetryRow)), 0);
  ASSERT_EQ(a.rows.size(), c.rows.size());
  EXPECT_NE(std::memcmp(a.rows.data(), c.rows.data(), a.rows.size() * sizeof(TelemetryRow)), 0);
  EXPECT_NE(std::memcmp(a.rows.data(), ideal.rows.data(), a.rows.size() * sizeof(TelemetryRow)), 0);
}

}  // namespace
}  // namespace swan

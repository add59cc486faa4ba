// The sensor suite and the navigation filter in the closed loop: the paper's missions flown on
// navigation-grade sensors, the telemetry keeping the true state while the controllers fly on the
// estimate, the ideal profile costing nothing, determinism and seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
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

TEST(NavigationClosedLoop, TheFig11PathStaysWithinItsBoundOnNavigationGradeSensors) {
  // The true deviation from the path, not the controller's own view of it: recomputed here from
  // the true position columns against the path's polyline is more than the test needs, so the
  // bound is checked on the controller's cross-track plus the largest position-estimate error
  // (|true deviation| <= |estimated deviation| + |position error|).
  for (int seed : {1, 2, 3}) {
    const RunResult r =
        RunScenario(ScenarioModel::Build(
                        LoadPreset("fig11_path", {"sensors.profile=mems_nav", "sensors.seed=" + std::to_string(seed)})),
                    nullptr);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
    const double seen = MetricValue(r, "cross_track_max_m");
    const double pos_err = MetricValue(r, "nav_position_error_max_m");
    std::printf(
        "[ measured ] fig11_path mems_nav seed %d: cross-track max %.3f m, position error max %.3f m, "
        "heading error rms %.3f deg\n",
        seed, seen, pos_err, MetricValue(r, "nav_heading_error_rms_deg"));
    EXPECT_LT(seen + pos_err, 0.8);
    EXPECT_GT(pos_err, 0.0);  // the filter ran: the estimate is not the truth
  }
}

TEST(NavigationClosedLoop, TheIdealProfileGivesTheControllerTheTruthAndIgnoresTheNavigationBlock) {
  // With the ideal profile every error column is exactly zero and the metrics are those of the
  // same run where the navigation block is changed (the filter does not run at all).
  CollectingSink a, b;
  const RunResult r = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", {"simulation.duration=30"})), &a);
  const RunResult q = RunScenario(
      ScenarioModel::Build(LoadPreset("fig11_path", {"simulation.duration=30", "navigation.gate_probability=0.9"})),
      &b);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(TelemetryRow)), 0);
  for (const TelemetryRow& row : a.rows) {
    for (int c = static_cast<int>(Col::kXErr); c <= static_cast<int>(Col::kCurrentZErr); ++c) {
      ASSERT_EQ(row[static_cast<std::size_t>(c)], 0.0) << kColumnNames[static_cast<std::size_t>(c)];
    }
  }
  EXPECT_EQ(MetricValue(r, "nav_position_error_max_m"), 0.0);
  EXPECT_EQ(MetricValue(q, "nav_heading_error_max_deg"), 0.0);
}

TEST(NavigationClosedLoop, TheIdealProfileAcceptsAnyVehicleRateSinceNoSensorIsSampled) {
  // The sensors' default rates (AHRS 100 Hz) are not checked against a slower vehicle loop when
  // nothing samples them; with a modelled profile the same rate is refused.
  EXPECT_NO_THROW(ScenarioModel::Build(LoadPreset("fig11_path", {"simulation.vehicle_rate=50"})));
  try {
    ScenarioModel::Build(LoadPreset("fig11_path", {"simulation.vehicle_rate=50", "sensors.profile=mems_nav"}));
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_EQ(e.violations()[0].key, "sensors.ahrs.rate");
  }
  const RunResult r = RunScenario(
      ScenarioModel::Build(LoadPreset("fig11_path", {"simulation.vehicle_rate=50", "sensors.profile=mems_nav",
                                                     "sensors.ahrs.rate=50", "simulation.duration=20"})),
      nullptr);
  EXPECT_EQ(r.status, RunStatus::kTimeUp) << r.message;
}

TEST(NavigationClosedLoop, TheThrustAxisExperimentsAreUnchangedByTheNavigationSensors) {
  // Fig. 4 holds the vehicle and steers the thrust axis open loop: the wrist loops use the drive
  // sensors only, so the navigation sensors must not change the axis tracking error (the roll the
  // reference axis is turned by comes from the estimate; 0.1 deg of roll noise is far below the
  // 0.5 deg claim).
  for (const char* preset : {"fig4_sine_comp", "fig4_sweep_5deg_1hz"}) {
    const RunResult ideal = RunScenario(ScenarioModel::Build(LoadPreset(preset)), nullptr);
    const RunResult mems = RunScenario(ScenarioModel::Build(LoadPreset(preset, {"sensors.profile=mems_nav"})), nullptr);
    const double a = MetricValue(ideal, "axis_error_max_deg"), b = MetricValue(mems, "axis_error_max_deg");
    std::printf("[ measured ] %s axis_error_max_deg: ideal %.4f, mems_nav %.4f\n", preset, a, b);
    EXPECT_NEAR(b, a, 0.01 * a) << preset;
  }
}

TEST(NavigationClosedLoop, TheTelemetryKeepsTheTruthAndTheErrorColumnsAreEstimateMinusTruth) {
  // A 3 deg heading bias the filter cannot see (it has no other heading reference): (1) the true
  // columns stay consistent (the recorded attitude turns the recorded body velocity into the
  // recorded motion of G), (2) heading_err = heading_est - heading, and it settles near the bias.
  const std::vector<std::string> o{"simulation.duration=60", "simulation.record_rate=1000", "sensors.profile=mems_nav",
                                   "sensors.ahrs.heading_bias_deg=3"};
  CollectingSink sink;
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig11_path", o));
  ASSERT_EQ(m.record_every, 1);
  const RunResult r = RunScenario(m, &sink);
  ASSERT_EQ(r.status, RunStatus::kTimeUp) << r.message;
  const double h = m.params.simulation.numerics.dt;
  double worst = 0.0, err_sum = 0.0;
  int n = 0;
  for (std::size_t i = 1; i + 1 < sink.rows.size(); ++i) {
    const TelemetryRow& a = sink.rows[i - 1];
    const TelemetryRow& b = sink.rows[i];
    const TelemetryRow& c = sink.rows[i + 1];
    const Vec3 moved =
        (Vec3(At(c, Col::kX), At(c, Col::kY), At(c, Col::kZ)) - Vec3(At(a, Col::kX), At(a, Col::kY), At(a, Col::kZ))) /
        (2.0 * h);
    const Mat3 R = RotationFromEuler({At(b, Col::kHeading), At(b, Col::kPitch), At(b, Col::kRoll)});
    worst = std::max(worst, (moved - R * Vec3(At(b, Col::kU), At(b, Col::kV), At(b, Col::kW))).norm());
    ASSERT_DOUBLE_EQ(At(b, Col::kHeadingErr), WrapPi(At(b, Col::kHeadingEst) - At(b, Col::kHeading)));
    ASSERT_DOUBLE_EQ(At(b, Col::kXErr), At(b, Col::kXEst) - At(b, Col::kX));
    if (At(b, Col::kT) > 30.0) {
      err_sum += At(b, Col::kHeadingErr);
      ++n;
    }
  }
  EXPECT_LT(worst, 1e-4);
  const double mean_err = RadToDeg(err_sum / n);
  std::printf("[ measured ] mean heading estimate error with a 3 deg AHRS bias: %.3f deg\n", mean_err);
  EXPECT_NEAR(mean_err, 3.0, 0.3);
}

TEST(NavigationClosedLoop, ANoisyRunIsBitwiseRepeatableAndItsSeedMatters) {
  const std::vector<std::string> base{"simulation.duration=5", "sensors.profile=mems_nav",
                                      "sensors.encoders.noise_deg=0.01"};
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

TEST(NavigationClosedLoop, TheFilterConvergesInTheLoopFromAWrongLaunchPositionAndHeading) {
  const RunResult r =
      RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", {"sensors.profile=mems_nav", "simulation.duration=60",
                                                                 "navigation.initial_position_error=[5, 0, 0]",
                                                                 "navigation.initial_heading_error_deg=20"})),
                  nullptr);
  // The position error starts at 5 m (the max metric sees it) and ends small. The heading is
  // measured directly by the AHRS: its first sample, fused at t = 0 before any metric sample,
  // removes the 20 deg at once (initial sigma 20 deg against 0.5 deg of AHRS noise).
  EXPECT_GT(MetricValue(r, "nav_position_error_max_m"), 4.5);
  EXPECT_LT(MetricValue(r, "nav_heading_error_max_deg"), 1.0);
  CollectingSink sink;
  (void)RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", {"sensors.profile=mems_nav", "simulation.duration=60",
                                                                   "navigation.initial_position_error=[5, 0, 0]",
                                                                   "navigation.initial_heading_error_deg=20"})),
                    &sink);
  const TelemetryRow& last = sink.rows.back();
  const double pos = Vec3(At(last, Col::kXErr), At(last, Col::kYErr), At(last, Col::kZErr)).norm();
  const double head = std::abs(RadToDeg(At(last, Col::kHeadingErr)));
  std::printf("[ measured ] after 60 s from 5 m / 20 deg off: position error %.3f m, heading error %.3f deg\n", pos,
              head);
  EXPECT_LT(pos, 0.3);
  EXPECT_LT(head, 1.0);
}

}  // namespace
}  // namespace swan

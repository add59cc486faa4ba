// swan tune's gain design (docs/analysis.md §9): the tuned gains re-evaluated independently by
// AttitudeLoopReports meet every target at every speed; the YAML fragment round-trips through the
// scenario loader; an impossible target is reported with its reason; the path of fig11 flown with
// the tuned gains.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/attitude_tune.hpp"
#include "swan/common/format.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {
namespace {

const std::vector<double> kSpeeds{0.3, 1.0, 2.0};

ScenarioModel Fig11(const std::vector<std::string>& overrides = {}) {
  const Preset* p = FindPreset("fig11_path");
  EXPECT_NE(p, nullptr);
  return ScenarioModel::Build(LoadScenarioText(p ? std::string(p->yaml) : std::string(), "fig11_path", overrides));
}

/// Tuned once for all tests (the search takes a few seconds).
const AttitudeTuneResult& Tuned() {
  static const AttitudeTuneResult r = TuneAttitude(Fig11(), TuneTargets{}, kSpeeds);
  return r;
}

double Metric(const RunResult& r, const char* name) {
  for (const swan::Metric& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return NAN;
}

TEST(AttitudeTune, TheTunedGainsMeetEveryTargetAtEverySpeedReevaluatedByTheMarginReports) {
  const AttitudeTuneResult& r = Tuned();
  for (const std::string& why : r.heading.unmet) ADD_FAILURE() << why;
  for (const std::string& why : r.pitch.unmet) ADD_FAILURE() << why;
  ASSERT_TRUE(r.refused.empty());
  // Independent evaluation: the scenario with the tuned gains through AttitudeLoopReports.
  ScenarioModel m = Fig11(TunedGainsOverrides(r.tuned));
  const AttitudeReports reports = AttitudeLoopReports(m, kSpeeds);
  ASSERT_TRUE(reports.refused.empty());
  int checked = 0;
  for (const LoopReport& lr : reports.loops) {
    if (lr.delay_samples != 1) continue;
    const LoopMargins& mm = lr.margins;
    EXPECT_TRUE(mm.closed_loop_stable) << lr.name;
    EXPECT_GE(mm.phase_margin_deg, 45.0) << lr.name;
    EXPECT_GE(mm.gain_margin_db, 6.0) << lr.name;
    EXPECT_GE(mm.delay_margin_samples, 2.0) << lr.name;
    if (lr.name.find("_U1_") != std::string::npos) {
      EXPECT_GE(mm.crossover_rad_s, 0.8) << lr.name;
    }
    // The bandwidth floor: no speed's loop is slower than 0.9 times the scenario's own.
    const AxisTuneResult& axis = lr.name.rfind("heading", 0) == 0 ? r.heading : r.pitch;
    for (const TunedSpeed& s : axis.speeds) {
      if (lr.name.find("_U" + FormatShortest(s.speed) + "_") != std::string::npos)
        EXPECT_GE(mm.crossover_rad_s, 0.9 * s.before.crossover_rad_s) << lr.name;
    }
    std::printf("%-18s PM %7.2f deg GM %6.2f dB DM %7.2f samples wc %5.2f rad/s\n", lr.name.c_str(),
                mm.phase_margin_deg, mm.gain_margin_db, mm.delay_margin_samples, mm.crossover_rad_s);
    ++checked;
  }
  EXPECT_EQ(checked, 6);
  // The scenario's own gains miss the phase margin target on heading at 0.3 m/s (docs/analysis.md
  // §8), so the tuner had something to do.
  EXPECT_LT(r.heading.speeds[0].before.phase_margin_deg, 45.0);
}

TEST(AttitudeTune, TheYamlFragmentRoundTripsThroughTheLoaderAndGivesTheSameMargins) {
  const AttitudeTuneResult& r = Tuned();
  const Preset* p = FindPreset("fig11_path");
  ASSERT_NE(p, nullptr);
  const ScenarioParams fragment = LoadScenarioText(TunedGainsYaml(r.tuned), "tuned_gains.yaml", {});
  for (const auto& [got, want] : {std::pair{fragment.controller.attitude.heading, r.tuned.heading},
                                  std::pair{fragment.controller.attitude.pitch, r.tuned.pitch}}) {
    EXPECT_EQ(got.t1, want.t1);
    EXPECT_EQ(got.t2, want.t2);
    EXPECT_EQ(got.k_y, want.k_y);
    EXPECT_EQ(got.t_f, want.t_f);
  }
  EXPECT_EQ(fragment.controller.attitude.schedule_max, r.tuned.schedule_max);
  ScenarioParams fig11 = LoadScenarioText(std::string(p->yaml), "fig11_path", {});
  fig11.controller.attitude.heading = fragment.controller.attitude.heading;
  fig11.controller.attitude.pitch = fragment.controller.attitude.pitch;
  fig11.controller.attitude.schedule_max = fragment.controller.attitude.schedule_max;
  const AttitudeReports a = AttitudeLoopReports(ScenarioModel::Build(fig11), kSpeeds);
  ASSERT_EQ(a.loops.size(), 12u);
  for (const LoopReport& lr : a.loops) {
    if (lr.delay_samples != 1) continue;
    const bool heading = lr.name.rfind("heading", 0) == 0;
    const AxisTuneResult& axis = heading ? r.heading : r.pitch;
    bool found = false;
    for (const TunedSpeed& s : axis.speeds) {
      if (lr.name.find("_U" +
                       std::string(s.speed == 0.3   ? "0.3"
                                   : s.speed == 1.0 ? "1"
                                                    : "2") +
                       "_") == std::string::npos)
        continue;
      found = true;
      EXPECT_EQ(lr.margins.phase_margin_deg, s.after.phase_margin_deg) << lr.name;
      EXPECT_EQ(lr.margins.gain_margin_db, s.after.gain_margin_db) << lr.name;
      EXPECT_EQ(lr.margins.delay_margin_samples, s.after.delay_margin_samples) << lr.name;
    }
    EXPECT_TRUE(found) << lr.name;
  }
}

TEST(AttitudeTune, AnImpossibleTargetIsReportedUnmetWithItsSpeedAndBestValue) {
  TuneTargets t;
  t.pm_min_deg = 89.0;
  const AttitudeTuneResult r = TuneAttitude(Fig11(), t, {1.0});
  EXPECT_FALSE(r.met());
  EXPECT_FALSE(r.heading.pm_met);
  ASSERT_FALSE(r.heading.unmet.empty());
  EXPECT_NE(r.heading.unmet[0].find("phase margin"), std::string::npos) << r.heading.unmet[0];
  EXPECT_NE(r.heading.unmet[0].find("1 m/s"), std::string::npos) << r.heading.unmet[0];
  EXPECT_LT(r.heading.speeds[0].after.phase_margin_deg, 89.0);
}

TEST(AttitudeTune, TheFig11PathFlownWithTheTunedGainsStaysWithinThePapersBound) {
  // Metric: the largest cross-track error of the 3-D path (paper: 0.8 m, the preset's criterion).
  const RunResult base = RunScenario(Fig11(), nullptr);
  const RunResult tuned = RunScenario(Fig11(TunedGainsOverrides(Tuned().tuned)), nullptr);
  ASSERT_TRUE(base.failed_criteria.empty()) << base.message;
  EXPECT_TRUE(tuned.failed_criteria.empty()) << tuned.message;
  EXPECT_EQ(tuned.status, base.status) << tuned.message;
  const double e0 = Metric(base, "cross_track_max_m"), e1 = Metric(tuned, "cross_track_max_m");
  std::printf("cross_track_max_m default %.4f tuned %.4f; rms %.4f / %.4f\n", e0, e1, Metric(base, "cross_track_rms_m"),
              Metric(tuned, "cross_track_rms_m"));
  EXPECT_LT(e1, 0.8);
}

TEST(AttitudeTune, TheDockingOfFig8FlownWithTheTunedGainsStillCompletesWithinItsCriteria) {
  // Metrics: the docking's criteria (position 0.5 m, speed 0.05 m/s, heading 3 deg at the object).
  const auto dock = [](const std::vector<std::string>& overrides) {
    const Preset* p = FindPreset("fig8_dock_plus90");
    EXPECT_NE(p, nullptr);
    return RunScenario(
        ScenarioModel::Build(LoadScenarioText(p ? std::string(p->yaml) : std::string(), "fig8", overrides)), nullptr);
  };
  const RunResult base = dock({});
  const RunResult tuned = dock(TunedGainsOverrides(Tuned().tuned));
  ASSERT_EQ(base.status, RunStatus::kCompleted) << base.message;
  EXPECT_EQ(tuned.status, RunStatus::kCompleted) << tuned.message;
  EXPECT_TRUE(tuned.failed_criteria.empty()) << tuned.message;
  for (const char* name : {"dock_position_error_m", "dock_final_speed_mps", "dock_heading_error_deg"})
    std::printf("%-24s default %.4f tuned %.4f\n", name, Metric(base, name), Metric(tuned, name));
}

TEST(AttitudeTune, TheFittedCapGivesTheSlowestSpeedTheLoopOfTheDesignThrust) {
  // Independent of the tuner: the level trim's thrust at 0.3 m/s is the drag d2x U^2, so the cap
  // that restores the 25 N design point's loop gain there is 25 / (d2x 0.09); with it the heading
  // loop at 0.3 m/s has (nearly) the margins of the 1 m/s loop, where the factor is 1.
  const AttitudeTuneResult& r = Tuned();
  const ScenarioModel m = Fig11();
  const double d2x = m.params.vehicle.d2x;
  EXPECT_NEAR(r.tuned.schedule_max, 25.0 / (d2x * 0.09), 1e-3 * r.tuned.schedule_max);
  EXPECT_EQ(r.schedule_max_before, 4.0);
  for (const AxisTuneResult* axis : {&r.heading, &r.pitch}) {
    ASSERT_EQ(axis->speeds.size(), 3u);
    const LoopMargins& slow = axis->speeds[0].after;
    const LoopMargins& cruise = axis->speeds[1].after;
    EXPECT_NEAR(slow.phase_margin_deg, cruise.phase_margin_deg, 2.0) << axis->axis;
    EXPECT_NEAR(slow.crossover_rad_s, cruise.crossover_rad_s, 0.05 * cruise.crossover_rad_s) << axis->axis;
    EXPECT_EQ(axis->speeds[1].factor_after, axis->speeds[1].factor_before);  // the design point is not touched
    // With the fitted schedule the pole placement meets every target, so its gains are kept.
    EXPECT_TRUE(axis->kept) << axis->axis;
  }
  EXPECT_EQ(r.tuned.heading.k_y, AttitudeBlockParams{}.k_y);
  EXPECT_EQ(r.tuned.pitch.t1, AttitudeBlockParams{}.t1);
}

TEST(AttitudeTune, TheBandwidthFloorKeepsTheSearchFromBuyingMarginWithASlowerLoop) {
  // On the scenario's schedule (cap 4) the gains must be searched. Without the floor the search
  // slows the heading loop at 0.3 m/s (the design that made the Monte Carlo studies worse,
  // docs/analysis.md §9.1); with it every crossover stays at 0.9 times the scenario's or more,
  // or the target is reported unmet.
  TuneTargets keep;
  keep.fit_schedule = false;
  TuneTargets unfloored = keep;
  unfloored.crossover_keep = 0.0;
  const AttitudeTuneResult with = TuneAttitude(Fig11(), keep, kSpeeds);
  const AttitudeTuneResult without = TuneAttitude(Fig11(), unfloored, kSpeeds);
  EXPECT_EQ(with.tuned.schedule_max, 4.0);
  EXPECT_FALSE(with.heading.kept);
  const TunedSpeed& slow = without.heading.speeds[0];
  EXPECT_LT(slow.after.crossover_rad_s, 0.9 * slow.before.crossover_rad_s);
  for (const TunedSpeed& s : with.heading.speeds) {
    const bool reported = !with.heading.crossover_met;
    EXPECT_TRUE(s.after.crossover_rad_s >= 0.9 * s.before.crossover_rad_s || reported) << s.speed;
  }
}

TEST(AttitudeTune, WithoutTheIntegralFloorTheMarginsAloneSoftenTheHeadingBlock) {
  // The reason for TuneTargets::integral_min_ratio (docs/analysis.md §9): left free, the search
  // halves the heading block's integral gain (and the docking of fig8 then fails, §9). On the
  // scenario's schedule: with the fitted one the gains meet every target and are not searched.
  TuneTargets t;
  t.integral_min_ratio = 0.0;
  t.fit_schedule = false;
  t.crossover_keep = 0.0;
  const AttitudeTuneResult r = TuneAttitude(Fig11(), t, kSpeeds);
  EXPECT_TRUE(r.met());
  EXPECT_LT(r.heading.gains.k_y, 0.75 * AttitudeBlockParams{}.k_y);
  EXPECT_GE(Tuned().heading.gains.k_y, AttitudeBlockParams{}.k_y);
}

}  // namespace
}  // namespace swan

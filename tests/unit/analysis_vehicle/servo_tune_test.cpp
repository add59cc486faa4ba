// swan tune --servo's gain design (docs/analysis.md §9.2): the tuned drive servo meets its targets
// as ServoLoopReports evaluates it, and the margins are confirmed without ComputeMargins by the
// closed loop's poles at the gain and delay where they say the loop goes unstable; the scenario's
// gains are kept when they already meet every target; an impossible target is refused with its
// reason; the Fig. 4 runs with the tuned gains still hold the paper's 0.5° bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swan/analysis/servo_loop.hpp"
#include "swan/analysis/servo_tune.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {
namespace {

ScenarioParams LoadPreset(const char* name, const std::vector<std::string>& overrides = {}) {
  const Preset* p = FindPreset(name);
  EXPECT_NE(p, nullptr) << name;
  return LoadScenarioText(p ? std::string(p->yaml) : std::string(), name, overrides);
}

/// Tuned once for all tests.
const ServoTuneResult& Tuned() {
  static const ServoTuneResult r = TuneServo(ScenarioModel::Build(LoadPreset("fig11_path")), ServoTuneTargets{});
  return r;
}

/// Largest pole magnitude of the loop closed with unit negative feedback.
double LargestPole(const StateSpace& loop) {
  const Eigen::VectorXcd z = ClosedLoopPoles(loop);
  double r = 0.0;
  for (Eigen::Index k = 0; k < z.size(); ++k) r = std::max(r, std::abs(z[k]));
  return r;
}

StateSpace Scaled(StateSpace s, double k) {
  s.C *= k;
  s.D *= k;
  return s;
}

TEST(ServoTune, TheScenariosServoMissesThePhaseTargetAndTheTunedOneMeetsEveryTargetOnEveryDrive) {
  const ServoTuneResult& r = Tuned();
  const ServoTuneTargets t;
  ASSERT_TRUE(r.met()) << (r.unmet.empty() ? "" : r.unmet.front());
  EXPECT_FALSE(r.kept);
  ASSERT_EQ(r.drives.size(), 3u);
  // Re-evaluated by the margin reports of the scenario with the tuned gains.
  ScenarioModel tuned = ScenarioModel::Build(LoadPreset("fig11_path"));
  tuned.params.controller.tvc.servo = r.tuned;
  int seen = 0;
  for (const LoopReport& l : ServoLoopReports(tuned)) {
    if (l.delay_samples != 1) continue;
    ++seen;
    EXPECT_TRUE(l.margins.closed_loop_stable) << l.name;
    EXPECT_GE(l.margins.phase_margin_deg, t.pm_min_deg) << l.name;
    EXPECT_GE(l.margins.gain_margin_db, t.gm_min_db) << l.name;
    EXPECT_GE(l.margins.delay_margin_samples, t.dm_min_samples) << l.name;
    EXPECT_GE(l.margins.crossover_rad_s, r.crossover_floor) << l.name;
  }
  EXPECT_EQ(seen, 3);
  for (const ServoDriveMargins& d : r.drives) {
    EXPECT_LT(d.before.phase_margin_deg, t.pm_min_deg) << d.name;
    EXPECT_NEAR(r.crossover_floor, t.crossover_keep * d.before.crossover_rad_s, 1e-9 * r.crossover_floor);
    std::printf("%s: PM %.2f -> %.2f deg, GM %.2f -> %.2f dB, DM %.2f -> %.2f samples, wc %.1f -> %.1f rad/s\n",
                d.name.c_str(), d.before.phase_margin_deg, d.after.phase_margin_deg, d.before.gain_margin_db,
                d.after.gain_margin_db, d.before.delay_margin_samples, d.after.delay_margin_samples,
                d.before.crossover_rad_s, d.after.crossover_rad_s);
  }
  std::printf("k_y %.6g -> %.6g, t_d %.6g -> %.6g\n", r.before.k_y, r.tuned.k_y, r.before.t_d, r.tuned.t_d);
  EXPECT_EQ(r.tuned.t_f, r.before.t_f);
  EXPECT_EQ(r.tuned.t_i, r.before.t_i);
}

/// The tuned scenario's servo loops with the one-sample delay, as `swan margins` reports them.
std::vector<LoopReport> TunedDelayedLoops() {
  ScenarioModel m = ScenarioModel::Build(LoadPreset("fig11_path"));
  m.params.controller.tvc.servo = Tuned().tuned;
  std::vector<LoopReport> out;
  for (const LoopReport& l : ServoLoopReports(m)) {
    if (l.delay_samples == 1) out.push_back(l);
  }
  return out;
}

TEST(ServoTune, TheGainMarginIsWhereTheClosedLoopsPolesLeaveTheUnitCircle) {
  const std::vector<LoopReport> loops = TunedDelayedLoops();
  ASSERT_EQ(loops.size(), 3u);
  for (const LoopReport& l : loops) {
    ASSERT_TRUE(std::isfinite(l.margins.gain_margin_db)) << l.name;
    const double k = std::pow(10.0, l.margins.gain_margin_db / 20.0);
    EXPECT_LT(LargestPole(l.loop), 1.0) << l.name;
    EXPECT_LT(LargestPole(Scaled(l.loop, 0.99 * k)), 1.0) << l.name;
    EXPECT_GT(LargestPole(Scaled(l.loop, 1.01 * k)), 1.0) << l.name;
  }
}

TEST(ServoTune, TheDelayMarginIsWhereOneMoreSampleOfDelayMakesTheClosedLoopUnstable) {
  const std::vector<LoopReport> loops = TunedDelayedLoops();
  ASSERT_EQ(loops.size(), 3u);
  for (const LoopReport& l : loops) {
    ASSERT_TRUE(std::isfinite(l.margins.delay_margin_samples)) << l.name;
    const int extra = static_cast<int>(std::floor(l.margins.delay_margin_samples));
    ASSERT_GE(extra, 2) << l.name;
    EXPECT_LT(LargestPole(Series(MakeDelay(extra, l.loop.dt), l.loop)), 1.0) << l.name;
    EXPECT_GT(LargestPole(Series(MakeDelay(extra + 1, l.loop.dt), l.loop)), 1.0) << l.name;
    std::printf("%s: DM %.3f samples, stable with %d more samples of delay, unstable with %d\n", l.name.c_str(),
                l.margins.delay_margin_samples, extra, extra + 1);
  }
  // The scenario's gains: the same check holds there.
  const ServoTuneResult& r = Tuned();
  const StateSpace motor = ScenarioSampledMotor(ScenarioModel::Build(LoadPreset("fig11_path")));
  const LoopMargins m0 = ComputeMargins(ServoLoop(motor, r.before, 1));
  const int extra0 = static_cast<int>(std::floor(m0.delay_margin_samples));
  EXPECT_LT(LargestPole(ServoLoop(motor, r.before, 1 + extra0)), 1.0);
  EXPECT_GT(LargestPole(ServoLoop(motor, r.before, 2 + extra0)), 1.0);
}

TEST(ServoTune, GainsThatAlreadyMeetEveryTargetAreKept) {
  const ServoTuneResult& r = Tuned();
  ScenarioModel m = ScenarioModel::Build(LoadPreset("fig11_path"));
  m.params.controller.tvc.servo = r.tuned;
  const ServoTuneResult again = TuneServo(m, ServoTuneTargets{});
  EXPECT_TRUE(again.kept);
  EXPECT_TRUE(again.met());
  EXPECT_EQ(again.tuned.k_y, r.tuned.k_y);
  EXPECT_EQ(again.tuned.t_d, r.tuned.t_d);
}

TEST(ServoTune, AnImpossibleTargetIsRefusedWithItsReason) {
  const ServoTuneResult r = TuneServo(ScenarioModel::Build(LoadPreset("fig11_path")),
                                      ServoTuneTargets{.pm_min_deg = 89.0, .gm_min_db = 40.0});
  EXPECT_FALSE(r.met());
  ASSERT_FALSE(r.unmet.empty());
  EXPECT_NE(r.unmet.front().find("drive1_servo_delay1"), std::string::npos) << r.unmet.front();
  bool phase = false;
  for (const std::string& why : r.unmet) phase = phase || why.find("phase margin [deg]") != std::string::npos;
  EXPECT_TRUE(phase);
}

TEST(ServoTune, TheYamlFragmentAndTheJsonCarryTheTunedGains) {
  const ServoTuneResult& r = Tuned();
  const ScenarioParams p = LoadScenarioText("controller:\n" + TunedServoYaml(r.tuned), "tuned_gains.yaml", {});
  EXPECT_NEAR(p.controller.tvc.servo.k_y, r.tuned.k_y, 1e-12 * r.tuned.k_y);
  EXPECT_NEAR(p.controller.tvc.servo.t_d, r.tuned.t_d, 1e-12 * r.tuned.t_d);
  EXPECT_EQ(p.controller.tvc.servo.t_i, r.tuned.t_i);
  const ScenarioParams q = LoadPreset("fig11_path", TunedServoOverrides(r.tuned));
  EXPECT_NEAR(q.controller.tvc.servo.k_y, r.tuned.k_y, 1e-12 * r.tuned.k_y);
  const nlohmann::json j = nlohmann::json::parse(AddServoToTuneJson(R"({"met": true, "overrides": []})", r));
  EXPECT_TRUE(j["met"].get<bool>());
  EXPECT_EQ(j["servo"]["drives"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["servo"]["gains"]["k_y"].get<double>(), r.tuned.k_y);
  EXPECT_EQ(j["overrides"].size(), 3u);
}

double AxisErrorMax(const ScenarioParams& p) {
  const RunResult run = RunScenario(ScenarioModel::Build(p), nullptr);
  for (const Metric& m : run.metrics) {
    if (m.name == "axis_error_max_deg") return m.value;
  }
  ADD_FAILURE() << "no axis_error_max_deg";
  return std::nan("");
}

TEST(ServoTune, TheFig4RunsWithFrictionCompensationKeepTheirHalfDegreeBoundWithTheTunedGains) {
  for (const char* name : {"fig4_sine_comp", "fig4_sweep_5deg_1hz", "fig4_sweep_20deg_0p25hz"}) {
    const ScenarioParams p = LoadPreset(name);
    const ServoTuneResult r = TuneServo(ScenarioModel::Build(p), ServoTuneTargets{});
    ASSERT_TRUE(r.met()) << name;
    ScenarioParams tuned = p;
    tuned.controller.tvc.servo = r.tuned;
    const double before = AxisErrorMax(p), after = AxisErrorMax(tuned);
    EXPECT_LT(before, 0.5) << name;
    EXPECT_LT(after, 0.5) << name;
    std::printf("%s: k_y %.6g t_d %.6g, axis_error_max_deg %.4f -> %.4f\n", name, r.tuned.k_y, r.tuned.t_d, before,
                after);
  }
}

}  // namespace
}  // namespace swan

// Preset-heading docking in a current (math.md §6.8, docs/guidance.md §12.3): the prediction made
// on the braking leg against what the plant then does, and the final_heading_policy choices.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mission_support.hpp"
#include "swan/common/error.hpp"
#include "swan/control/docking_feasibility.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {
namespace {

using mission_test::DockCurrent;
using mission_test::MetricValue;
using mission_test::PaperScenario;

RunResult RunDock(const char* scenario, const std::vector<std::string>& overrides) {
  return RunScenario(LoadAndBuildScenario(PaperScenario(scenario), overrides), nullptr);
}

double Limit(const char* scenario) {
  const ScenarioModel m = LoadAndBuildScenario(PaperScenario(scenario), {});
  return PresetHoldCrossLimit(m.params.mission.dock, m.params.controller.vehicle_model);
}

// With the default policy (exact) a current clearly across the final heading ends the docking on
// the braking leg, before any arrival, with the estimate, the limit and the heading into it.
TEST(DockingInACurrent, AClearCrossCurrentIsRefusedOnTheBrakingLegNamingIt) {
  const RunResult r = RunDock("fig8_dock_plus90", {DockCurrent("fig8_dock_plus90", -0.05, -0.05)});
  EXPECT_EQ(r.status, RunStatus::kMissionFailed) << r.message;
  EXPECT_NE(r.message.find("docking refused on the braking leg"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("is -0.050 +- 0.000 m/s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("more than the 0.009 m/s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("into_current would accept it"), std::string::npos) << r.message;
  EXPECT_EQ(MetricValue(r, "dock_hold_prediction"), 0.0);
  EXPECT_EQ(MetricValue(r, "dock_arrivals"), 0.0);
  // On the braking leg: within its 2.5 m of P0 and not yet stopped.
  EXPECT_LT(MetricValue(r, "dock_position_error_m"), 2.5 + 1.0);
  EXPECT_GT(MetricValue(r, "final_speed_mps"), 0.1);
}

// into_current gives the heading up for the current's and says so; a change beyond
// final_heading_change_max is refused as with exact.
TEST(DockingInACurrent, IntoCurrentGivesTheHeadingUpAndSaysSo) {
  const std::string current = DockCurrent("fig8_dock_plus90", -0.05, -0.05);  // 45° off the axis
  const RunResult r = RunDock("fig8_dock_plus90", {current, "mission.dock.final_heading_policy=into_current"});
  EXPECT_EQ(MetricValue(r, "dock_heading_released"), 1.0);
  EXPECT_NE(r.message.find("final_heading_policy into_current"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("(135.0 deg, 45.0 deg from it)"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("docking refused"), std::string::npos) << r.message;
  EXPECT_EQ(MetricValue(r, "dock_heading_error_deg"), 0.0);  // no heading criterion once released

  const RunResult narrow = RunDock("fig8_dock_plus90", {current, "mission.dock.final_heading_policy=into_current",
                                                        "mission.dock.final_heading_change_max_deg=30"});
  EXPECT_EQ(narrow.status, RunStatus::kMissionFailed) << narrow.message;
  EXPECT_NE(narrow.message.find("beyond final_heading_change_max 30.0 deg"), std::string::npos) << narrow.message;
  EXPECT_EQ(MetricValue(narrow, "dock_heading_released"), 0.0);
}

// The verdict made again at rest (docs/guidance.md §12.10): two rows of the cross-current study
// (scenarios/studies/dock_mc_cross_current.sweep.yaml) on navigation-grade sensors whose
// braking-leg estimate gave the benefit of the doubt. Stopped outside the tolerances, the current
// estimated at rest is beyond the limit: with exact the docking is refused there, naming it (row 3,
// 0.026 m/s across against 0.009 m/s), with into_current the heading is given up and the free hold
// docks (row 0). Before, both retried until "4 approaches stopped at P0 outside the tolerances".
TEST(DockingInACurrent, AtRestAtP0TheEstimateDecidesAgain) {
  const std::string base = mission_test::StudyScenario("dock_mc_base");
  const RunResult exact =
      RunScenario(LoadAndBuildScenario(base, {"initial.heading_deg=55.700586", "environment.current=[-0.0263,0,-0.056]",
                                              "sensors.seed=737835833", "mission.dock.final_heading_policy=exact"}),
                  nullptr);
  EXPECT_EQ(exact.status, RunStatus::kMissionFailed) << exact.message;
  EXPECT_NE(exact.message.find("docking refused at rest at P0"), std::string::npos) << exact.message;
  EXPECT_EQ(MetricValue(exact, "dock_hold_prediction"), 0.0);
  EXPECT_GE(MetricValue(exact, "dock_cross_current_mps"), 0.0092);

  const RunResult release = RunScenario(
      LoadAndBuildScenario(base, {"initial.heading_deg=-35.970623", "environment.current=[-0.0152,0,-0.0922]",
                                  "sensors.seed=921806865", "mission.dock.final_heading_policy=into_current"}),
      nullptr);
  EXPECT_EQ(release.status, RunStatus::kCompleted) << release.message;
  EXPECT_EQ(MetricValue(release, "dock_heading_released"), 1.0);
  EXPECT_NE(release.message.find("at rest at P0"), std::string::npos) << release.message;
  EXPECT_LE(MetricValue(release, "dock_position_error_m"), 0.5);
}

// The heading given up in a strong cross current (docs/guidance.md §12.11): rows 86 and 135 of the
// cross-current study (0.12 m/s, into_current released on the braking leg). With the free hold's
// PD on G they homed four times and stopped 0.3-0.5 m from P0, where each turn of the hull moved G
// off again; with the PD on the centre of percussion they arrive and hold.
TEST(DockingInACurrent, GivenUpInAStrongCrossCurrentTheFreeHoldArrivesAndHolds) {
  const std::string base = mission_test::StudyScenario("dock_mc_base");
  struct Row {
    const char* heading;
    const char* current;
    const char* seed;
  };
  for (const Row& row :
       {Row{"-147.036292", "[-0.0959,0,0.073]", "1906625950"}, Row{"-35.651701", "[-0.1093,0,0.0541]", "605931914"}}) {
    SCOPED_TRACE(row.current);
    const RunResult r = RunScenario(
        LoadAndBuildScenario(
            base, {std::string("initial.heading_deg=") + row.heading, std::string("environment.current=") + row.current,
                   std::string("sensors.seed=") + row.seed, "mission.dock.final_heading_policy=into_current"}),
        nullptr);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
    EXPECT_EQ(MetricValue(r, "dock_heading_released"), 1.0);
    EXPECT_LE(MetricValue(r, "dock_position_error_m"), 0.5);
    EXPECT_LE(MetricValue(r, "dock_final_speed_mps"), 0.05);
  }
}

// The limit against the plant, flown on regardless (attempt), on the three preset dockings: half
// the limit across the axis is held to either side, twice the limit to neither. (The plant holds
// somewhat more than the limit on one side, 0.011-0.014 m/s, docs/guidance.md §12.3: the
// prediction is on the safe side.)
TEST(DockingInACurrent, ThePredictedLimitSeparatesTheCurrentsThatAreHeldFromThoseThatAreNot) {
  for (const char* scenario : {"fig8_dock_plus90", "fig8_dock_minus90", "dock_behind"}) {
    const double limit = Limit(scenario);
    for (const double across : {-0.5 * limit, 0.5 * limit, -2.0 * limit, 2.0 * limit}) {
      SCOPED_TRACE(std::string(scenario) + ", across " + std::to_string(across) + " m/s");
      const RunResult r =
          RunDock(scenario, {DockCurrent(scenario, 0.0, across), "mission.dock.final_heading_policy=attempt"});
      const bool predicted = MetricValue(r, "dock_hold_prediction") == 1.0;
      const bool held = r.status == RunStatus::kCompleted && MetricValue(r, "dock_position_error_m") <= 0.5;
      EXPECT_EQ(predicted, std::abs(across) <= limit) << r.message;
      EXPECT_EQ(held, predicted) << r.message;
      if (!predicted) {
        EXPECT_NE(r.message.find("final_heading_policy attempt"), std::string::npos) << r.message;
      }
    }
  }
}

// In still water and along the axis nothing is refused, and the prediction is recorded.
TEST(DockingInACurrent, StillWaterAndAHeadCurrentArePredictedHoldable) {
  for (const double along : {0.0, -0.1}) {
    const RunResult r = RunDock("fig8_dock_plus90", {DockCurrent("fig8_dock_plus90", along, 0.0)});
    EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
    EXPECT_EQ(MetricValue(r, "dock_hold_prediction"), 1.0);
    EXPECT_NEAR(MetricValue(r, "dock_cross_current_mps"), 0.0, 1e-3);
  }
  // A free final heading makes no prediction.
  EXPECT_EQ(MetricValue(RunDock("fig8_dock_free", {}), "dock_hold_prediction"), -1.0);
}

TEST(DockingInACurrent, APolicyOnAFreeHeadingDockingIsAnError) {
  for (const char* policy : {"into_current", "attempt"}) {
    try {
      (void)LoadAndBuildScenario(PaperScenario("fig8_dock_free"),
                                 {std::string("mission.dock.final_heading_policy=") + policy});
      ADD_FAILURE() << policy << " accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("mission.dock.final_heading_policy"), std::string::npos) << what;
      EXPECT_NE(what.find("preset final heading only"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace swan

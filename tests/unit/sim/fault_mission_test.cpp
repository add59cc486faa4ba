// Missions that cannot succeed end, within their simulated-time limit, with a failure: a wrist
// drive seized in the middle of a docking, and a current stronger than the vehicle can stem.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "swan/io/presets.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/common/angles.hpp"
#include "swan/sim/scenario.hpp"
#include "unit/sim/sim_test_util.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {
namespace {

using testing::CollectingSink;
using testing::LoadPreset;

double At(const TelemetryRow& row, Col c) { return row[static_cast<std::size_t>(c)]; }

/// The run ended by itself (not by the wall clock), inside its simulated-time limit, as a failure.
void ExpectAnEndedFailure(const ScenarioParams& p, const RunResult& r) {
  EXPECT_NE(r.status, RunStatus::kWallTimeout) << r.message;
  EXPECT_NE(r.status, RunStatus::kCompleted) << r.message;
  EXPECT_LE(r.sim_time, p.simulation.scheduler.duration + 1e-9);
  EXPECT_FALSE(RunSucceeded(r)) << ToString(r.status);
  EXPECT_FALSE(r.metrics.empty());
  EXPECT_TRUE(r.status != RunStatus::kTimeUp || !r.failed_criteria.empty())
      << "a finished run must name the criteria it missed";
}

TEST(FaultMission, ADockingWithADriveStuckAtTwentySecondsEndsAsAFailureWithinItsTimeLimit) {
  const ScenarioParams p = LoadPreset("fig8_dock_free", {"drives.fault_motor=1", "drives.fault_time=20",
                                                         "drives.fault_kind=stuck"});
  CollectingSink s;
  const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
  ExpectAnEndedFailure(p, r);
  // The fault really acted: joint 1 is frozen in every row after the fault time.
  double theta1_at_fault = 0.0;
  bool seen = false;
  int frozen_rows = 0;
  for (const TelemetryRow& row : s.rows) {
    if (At(row, Col::kT) < 20.0 + 2e-3) continue;
    if (!seen) {
      theta1_at_fault = At(row, Col::kTheta1);
      seen = true;
    }
    EXPECT_EQ(At(row, Col::kTheta1), theta1_at_fault) << "t = " << At(row, Col::kT);
    ++frozen_rows;
  }
  EXPECT_GE(frozen_rows, 2);
  EXPECT_GT(r.sim_time, 20.0);  // it ran into the fault, it did not stop before it
}

TEST(FaultMission, ACurrentStrongerThanTheVehicleEndsTheDockingAsAFailureWithoutHanging) {
  // A steady 2 m/s along X0: the vehicle cannot hold the dock point against it (it is swept away).
  // 100 s of the 400 s mission keep the sanitizer build fast; the drift is plain by then.
  const ScenarioParams p = LoadPreset("fig8_dock_free", {"environment.current=[2, 0, 0]",
                                                         "simulation.duration=100"});
  const RunResult r = RunScenario(ScenarioModel::Build(p), nullptr);
  ExpectAnEndedFailure(p, r);
  const double miss = [&r] {
    for (const Metric& m : r.metrics) {
      if (m.name == "dock_position_error_m") return m.value;
    }
    return -1.0;
  }();
  EXPECT_GT(miss, 20.0) << "the vehicle should have been swept away from the dock point";
}


TEST(FaultMission, ADockingWithTheWristSaturatedAtTwoDegreesEndsAsAFailureWithoutHanging) {
  // A wrist limited to a 2 deg cone cannot give the steering moment the approach needs: the thrust
  // axis sits on its limit and the mission does not complete inside its time limit.
  const ScenarioParams p = LoadPreset("fig8_dock_plus90", {"wrist.tilt_max_deg=2", "simulation.duration=150"});
  CollectingSink s;
  const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
  ExpectAnEndedFailure(p, r);
  double max_tilt = 0.0;
  for (const TelemetryRow& row : s.rows) {
    const TiltAzimuth ta = ToTiltAzimuth({At(row, Col::kDeltaDRef), At(row, Col::kDeltaRRef)});
    max_tilt = std::max(max_tilt, ta.tilt);
  }
  EXPECT_LE(max_tilt, DegToRad(2.0) + 1e-9) << "the limit must hold";
  EXPECT_GE(max_tilt, DegToRad(2.0) - 1e-6) << "the wrist must really have been saturated";
}

}  // namespace
}  // namespace swan

namespace swan {
namespace {

// The failure message names the real cause, read from the navigation estimate: a current across
// the docking axis only when one is estimated, the final heading only when the mission sets one.
std::string FailureOf(const char* preset, const std::vector<std::string>& overrides) {
  const RunResult r = RunScenario(ScenarioModel::Build(testing::LoadPreset(preset, overrides)), nullptr);
  EXPECT_EQ(r.status, RunStatus::kMissionFailed) << preset << ": " << r.message;
  return r.message;
}

TEST(DockingFailureText, WithoutACurrentTheDriftIsNotBlamedOnOne) {
  // The paper's geometry without the long approach (approach_length 0) stops with sideways motion
  // left from the approach, in still water.
  for (const char* preset : {"fig8_dock_free", "fig8_dock_plus90"}) {
    const std::string m = FailureOf(preset, {"mission.dock.approach_length=0"});
    EXPECT_NE(m.find("no water current is estimated"), std::string::npos) << m;
    EXPECT_EQ(m.find("the estimated water current across the axis is"), std::string::npos) << m;
    EXPECT_EQ(m.find("final heading"), std::string::npos) << m;
  }
}

TEST(DockingFailureText, ACrossCurrentIsNamedWithItsEstimateAndThePresetHeading) {
  for (const char* profile : {"ideal", "mems_nav"}) {
    const std::string m = FailureOf("fig8_dock_plus90", {"environment.current=[0.1, 0, 0]",
                                                         std::string("sensors.profile=") + profile});
    EXPECT_NE(m.find("the estimated water current across the axis is"), std::string::npos) << m;
    EXPECT_NE(m.find("not with the final heading 90.0 deg"), std::string::npos) << m;
    EXPECT_EQ(m.find("no water current"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace swan

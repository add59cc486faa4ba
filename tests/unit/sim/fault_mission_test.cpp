// Drive faults in a mission (docs/faults.md): a stuck or runaway drive is found and the docking
// still succeeds on the two others; no fault is found in a fault-free paper scenario. And a
// mission that cannot succeed (a current stronger than the vehicle can stem) ends as a failure
// within its simulated-time limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/wrist/wrist.hpp"
#include "unit/sim/sim_test_util.hpp"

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

/// When the controller decided a fault, from the telemetry: (time, drive 1..3, class); drive 0 if never.
struct Found {
  double t{-1.0};
  int drive{0};
  int kind{0};
};
Found FirstFault(const std::vector<TelemetryRow>& rows) {
  for (const TelemetryRow& row : rows) {
    if (At(row, Col::kFaultDrive) > 0.0) {
      return {At(row, Col::kT), static_cast<int>(At(row, Col::kFaultDrive)),
              static_cast<int>(At(row, Col::kFaultClass))};
    }
  }
  return {};
}

TEST(FaultMission, AStuckOrRunawayDriveIsFoundWithinHalfASecondAndTheDockingStillCompletes) {
  // Each drive, each detectable kind, at 20 s of the free docking: before the degraded mode every
  // stuck case ended as fk_failed 0.4 s after the fault (docs/faults.md).
  for (const char* kind : {"stuck", "runaway"}) {
    for (int drive = 1; drive <= 3; ++drive) {
      // A 30 s hold: with a held drive the 120 s default hold is not kept yet (docs/faults.md).
      const ScenarioParams p =
          LoadPreset("fig8_dock_free", {"drives.fault_motor=" + std::to_string(drive), "drives.fault_time=20",
                                        std::string("drives.fault_kind=") + kind, "mission.dock.hold=30"});
      CollectingSink s;
      const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
      const std::string what = std::string(kind) + " drive " + std::to_string(drive);
      // The degraded mode trades accuracy for the roll bound (docs/faults.md): the docking
      // completes within the 1.5 m, not the paper's 0.5 m criterion.
      EXPECT_EQ(r.status, RunStatus::kCompleted) << what << ": " << r.message;
      for (const Metric& x : r.metrics) {
        if (x.name == "dock_position_error_m") {
          EXPECT_LE(x.value, 1.5) << what;
        }
      }
      EXPECT_TRUE(r.fault.held) << what;
      EXPECT_LE(r.fault.roll_max_abs_deg, 8.0) << what;
      const Found f = FirstFault(s.rows);
      EXPECT_EQ(f.drive, drive) << what;
      EXPECT_EQ(f.kind, std::string(kind) == "stuck" ? 1 : 2) << what;
      EXPECT_GE(f.t, 20.0) << what;
      EXPECT_LE(f.t, 20.5) << what;
      if (std::string(kind) == "stuck") {
        // The fault really acted: the joint is frozen in every row after the fault time.
        double frozen = NAN;
        for (const TelemetryRow& row : s.rows) {
          if (At(row, Col::kT) < 20.0 + 2e-3) continue;
          const double th = row[static_cast<std::size_t>(Col::kTheta1) + static_cast<std::size_t>(drive - 1)];
          if (std::isnan(frozen)) frozen = th;
          EXPECT_EQ(th, frozen) << what << " t = " << At(row, Col::kT);
        }
      }
    }
  }
}

TEST(FaultMission, NoFaultIsFoundInAnyPaperScenario) {
  for (const Preset& preset : PaperPresets()) {
    for (const char* profile : {"ideal", "mems_nav"}) {
      const ScenarioParams p =
          LoadPreset(std::string(preset.name).c_str(), {std::string("sensors.profile=") + profile});
      CollectingSink s;
      RunScenario(ScenarioModel::Build(p), &s);
      EXPECT_EQ(FirstFault(s.rows).drive, 0) << preset.name << " " << profile << " at t = " << FirstFault(s.rows).t;
    }
  }
}

TEST(FaultMission, AWeakDriveIsFoundAsWeakWithinHalfASecondAndStaysInUse) {
  // Half the motor torque lost on each drive in turn, at 20 s of the free docking.
  for (int drive = 1; drive <= 3; ++drive) {
    const ScenarioParams p =
        LoadPreset("fig8_dock_free", {"drives.fault_motor=" + std::to_string(drive), "drives.fault_time=20",
                                      "drives.fault_kind=slowed", "drives.fault_torque_scale=0.5"});
    CollectingSink s;
    const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << drive << ": " << r.message;
    const Found f = FirstFault(s.rows);
    EXPECT_EQ(f.drive, drive);
    EXPECT_EQ(f.kind, 3);
    EXPECT_GE(f.t, 20.0);
    EXPECT_LE(f.t, 20.5);
    EXPECT_EQ(r.fault.kind, "weak");
    EXPECT_FALSE(r.fault.held) << "a weak drive stays in use";
    // The estimate of the torque left is near the injected 0.5 (the load it ignores is small).
    EXPECT_NEAR(r.fault.torque_ratio, 0.5, 0.2);
  }
}

TEST(FaultMission, AWeakDriveIsFoundWhileTheVehicleHoldsStation) {
  // At 110 s of docking mission 2 the vehicle brakes and holds P0: the propeller turns slowly and
  // reverses, the duct spin with it, and a healthy drive needs only 1.4-2.6 times its dry friction.
  // The torque floor k_w = 1.2 (math.md §5.1.1) lets the test run there.
  for (int drive = 1; drive <= 3; ++drive) {
    const ScenarioParams p =
        LoadPreset("fig8_dock_plus90", {"drives.fault_motor=" + std::to_string(drive), "drives.fault_time=110",
                                        "drives.fault_kind=slowed", "drives.fault_torque_scale=0.5"});
    CollectingSink s;
    const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
    const Found f = FirstFault(s.rows);
    EXPECT_EQ(f.drive, drive);
    EXPECT_EQ(f.kind, 3);
    EXPECT_GE(f.t, 110.0);
    EXPECT_LE(f.t, 110.5) << "drive " << drive;
    EXPECT_EQ(r.status, RunStatus::kCompleted) << drive << ": " << r.message;
  }
}

TEST(FaultMission, TheWeakTestPausesWhileTheShaftAcceleratesHard) {
  // A fault-free docking on mems_nav sensors in a weak cross current (0.091 m/s): a row of the
  // fault_false_alarm study's draws (scenarios/studies/) run with the settings below (the friction
  // learning and the memory over pauses, which came later, off, so that the bound's own effect is
  // what is measured; the full speed tolerance as the arrival test; the docking flown on although
  // the current is beyond what the preset hold carries, final_heading_policy attempt; the filter
  // without its at-rest density). A healthy joint decelerating hard reads as weak for 89 ms of the
  // 100 ms persistence when the inertial share is not bounded; with the default bound
  // (weak_max_inertial_share = 1) the same run stays far from a false alarm. (The row first used
  // here, 188, no longer replays its deceleration since the preset docking changed,
  // docs/guidance.md §12.12.)
  const std::vector<std::string> row = {"sensors.profile=mems_nav",
                                        "mission.dock.final_heading_policy=attempt",
                                        "sensors.seed=1775450359",
                                        "mission.dock.arrival_speed_share=1",
                                        "environment.current=[0.0640952336534709, 0, 0.0640952336534709]",
                                        "controller.fault_detection.friction_learn_time=0",
                                        "controller.fault_detection.weak_max_pause=0",
                                        "navigation.model_accel_noise_at_rest=0"};
  std::vector<std::string> unbounded = row;
  unbounded.push_back("controller.fault_detection.weak_max_inertial_share=100");
  const RunResult with_bound = RunScenario(ScenarioModel::Build(LoadPreset("fig8_dock_plus90", row)), nullptr);
  const RunResult without = RunScenario(ScenarioModel::Build(LoadPreset("fig8_dock_plus90", unbounded)), nullptr);
  EXPECT_EQ(with_bound.fault.drive, 0);
  EXPECT_GT(without.fault.peak_weak_time, 0.8) << "the hard deceleration must reach the test without the bound";
  EXPECT_LT(with_bound.fault.peak_weak_time, 0.3);
}

TEST(FaultMission, ADriveWithMoreFrictionThanEstimatedIsLearnedNotFlagged) {
  // Row 0 of scenarios/studies/path_noise_friction.sweep.yaml: the drives' real dry friction is
  // 2.2 times the controller's estimate. With the fixed estimate drive 1 read as weak at 4.5 s;
  // with each drive's friction learned (math.md §5.1.3) nothing is found, and what was learned
  // exceeds what the fault-free nominal run learns (the wrist load the model ignores) by the
  // friction added: 0.0221 - 0.01 N*m.
  const double friction = 0.0221428599331792;
  const std::vector<std::string> row = {"sensors.profile=mems_nav",
                                        "sensors.seed=1737092545",
                                        "sensors.ahrs.heading_noise_deg=1.140378",
                                        "sensors.ahrs.pitch_noise_deg=0.057654",
                                        "sensors.ahrs.roll_noise_deg=0.386250",
                                        "sensors.ahrs.gyro_noise_deg_s=0.048226",
                                        "drives.coulomb_friction=" + std::to_string(friction)};
  std::vector<std::string> fixed = row;
  fixed.push_back("controller.fault_detection.friction_learn_time=0");
  const RunResult learned = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", row)), nullptr);
  const RunResult nominal = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", {row[0], row[1]})), nullptr);
  const RunResult without = RunScenario(ScenarioModel::Build(LoadPreset("fig11_path", fixed)), nullptr);
  EXPECT_EQ(learned.fault.drive, 0) << learned.fault.kind << " at " << learned.fault.time;
  EXPECT_LT(learned.fault.peak_weak_time, 0.5);
  EXPECT_EQ(without.fault.kind, "weak") << "the case the learning is for";
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(learned.fault.friction_learned[k] - nominal.fault.friction_learned[k], friction - 0.01,
                0.1 * (friction - 0.01))
        << "drive " << k + 1;
  }
}

TEST(FaultMission, AWeakDriveWithNinetyPercentOfItsTorqueIsNotFlagged) {
  // The limit of the test (docs/faults.md): 10 % lost is inside the threshold of 0.75.
  const ScenarioParams p = LoadPreset("fig8_dock_free", {"drives.fault_motor=2", "drives.fault_time=20",
                                                         "drives.fault_kind=slowed", "drives.fault_torque_scale=0.9"});
  const RunResult r = RunScenario(ScenarioModel::Build(p), nullptr);
  EXPECT_EQ(r.fault.drive, 0);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
}

double MaxAbsRollAfter(const std::vector<TelemetryRow>& rows, double t0) {
  double m = 0.0;
  for (const TelemetryRow& row : rows) {
    if (At(row, Col::kT) >= t0) m = std::max(m, std::abs(At(row, Col::kRoll)));
  }
  return m;
}

TEST(FaultMission, TheRollBoundHoldsInTheDegradedModeWhereItWouldOtherwiseBeExceeded) {
  // A stuck drive at 15 s of fig8_dock_plus90: full thrust on the first leg, the duct stops.
  const std::vector<std::string> fault = {"drives.fault_motor=1", "drives.fault_time=15", "drives.fault_kind=stuck"};
  std::vector<std::string> unbounded = fault;
  unbounded.push_back("controller.fault_detection.roll_max_deg=45");  // half of it above the full-thrust roll
  CollectingSink free_roll, bounded;
  const RunResult r_free = RunScenario(ScenarioModel::Build(LoadPreset("fig8_dock_plus90", unbounded)), &free_roll);
  const RunResult r = RunScenario(ScenarioModel::Build(LoadPreset("fig8_dock_plus90", fault)), &bounded);
  // The default bound, roll_max_deg = 8.
  EXPECT_GT(RadToDeg(MaxAbsRollAfter(free_roll.rows, 15.0)), 8.0) << "the case must exceed the bound without it";
  EXPECT_LE(RadToDeg(MaxAbsRollAfter(bounded.rows, 15.0)), 8.0);
  EXPECT_NE(r.status, RunStatus::kFkFailed) << r.message;
  EXPECT_TRUE(r.fault.held);
  EXPECT_LE(r.fault.roll_max_abs_deg, 8.0);
  EXPECT_NE(r_free.status, RunStatus::kFkFailed);
}

TEST(FaultMission, APropellerReversalInTheDegradedModeKeepsTheRollWithinItsBound) {
  // Drive 1 stuck at 60 s of fig8_dock_plus90: the vehicle brakes and holds P0 on two drives,
  // reversing the propeller, whose unbalanced torque then reverses too. As a step that rolled the
  // hull to 9.4 deg; moved through zero at the ramp's rate it stays within roll_max_deg = 8.
  const ScenarioParams p =
      LoadPreset("fig8_dock_plus90", {"drives.fault_motor=1", "drives.fault_time=60", "drives.fault_kind=stuck"});
  CollectingSink s;
  const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
  EXPECT_TRUE(r.fault.held);
  EXPECT_LE(RadToDeg(MaxAbsRollAfter(s.rows, 60.0)), 8.0);
  EXPECT_TRUE(r.status == RunStatus::kCompleted || r.status == RunStatus::kDegradedFailed) << r.message;
}

TEST(FaultMission, AMissionThatFailsOnTwoDrivesEndsWithTheDegradedStatusAndBothReasons) {
  // Drive 1 stuck at 60 s of dock_behind on navigation-grade sensors: the docking on two drives
  // does not settle within the 120 s hold; the run says it failed in the degraded mode, and why.
  // (Every shipped preset docking now completes on two drives, whichever drive is held at 60 or
  // 90 s, with ideal sensors and, at the navigation defaults, with mems_nav: docs/faults.md. The
  // run keeps the filter tuning under which this one fails, the at-rest density off, and the
  // docking of that time: the arrival at the full heading tolerance and the re-approach from P1;
  // with today's aligning at rest and 25 m re-approach it is still re-approaching when the 400 s
  // run out, `finished`.)
  const ScenarioParams p =
      LoadPreset("dock_behind", {"drives.fault_motor=1", "drives.fault_time=60", "drives.fault_kind=stuck",
                                 "sensors.profile=mems_nav", "navigation.model_accel_noise_at_rest=0",
                                 "mission.dock.arrival_heading_share=1", "mission.dock.reapproach_length=0"});
  const RunResult r = RunScenario(ScenarioModel::Build(p), nullptr);
  ASSERT_EQ(r.status, RunStatus::kDegradedFailed) << r.message;
  EXPECT_EQ(ToString(r.status), "degraded_failed");
  EXPECT_NE(r.message.find("drive 1 stuck at t = 60.04"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("two drives"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("docking:"), std::string::npos) << "the mission's own reason: " << r.message;
  EXPECT_FALSE(RunSucceeded(r));
}

TEST(FaultMission, AnUnreachableTargetInTheDegradedModeEndsWithItsOwnStatusAndReason) {
  // A roll bound of 0.1 deg leaves the propeller a thrust that cannot drive the vehicle at
  // degraded_min_speed: the mission ends when the stuck drive is found.
  const ScenarioParams p =
      LoadPreset("fig8_dock_plus90", {"drives.fault_motor=3", "drives.fault_time=30", "drives.fault_kind=stuck",
                                      "controller.fault_detection.roll_max_deg=0.1"});
  const RunResult r = RunScenario(ScenarioModel::Build(p), nullptr);
  EXPECT_EQ(r.status, RunStatus::kDegradedUnreachable) << r.message;
  EXPECT_EQ(ToString(r.status), "degraded_unreachable");
  EXPECT_NE(r.message.find("drive 3 stuck"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("degraded_min_speed"), std::string::npos) << r.message;
  EXPECT_LT(r.fault.speed_max, 0.2);
  EXPECT_FALSE(RunSucceeded(r));
  EXPECT_LE(r.sim_time, 30.6);
}

TEST(FaultMission, TheSummaryCarriesTheFaultBlock) {
  const ScenarioParams p =
      LoadPreset("fig11_path", {"drives.fault_motor=2", "drives.fault_time=40", "drives.fault_kind=runaway"});
  const ScenarioModel m = ScenarioModel::Build(p);
  const RunResult r = RunScenario(m, nullptr);
  const std::string j = SummaryJson(m, r, "");
  for (const char* key : {"\"fault\"", "\"injected\"", "\"delay_s\"", "\"class\": \"runaway\"", "\"degraded\"",
                          "\"reachable_tilt_min_deg\"", "\"roll_max_abs_deg\"", "\"peaks\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  }
  EXPECT_EQ(r.fault.drive, 2);
  EXPECT_GE(r.fault.time - r.fault.injected_time, 0.0);
  EXPECT_LE(r.fault.time - r.fault.injected_time, 0.5);
  // The reachable set covers the tilt limit the guidance may ask for, in every direction.
  EXPECT_GT(r.fault.reach_tilt_min_deg, RadToDeg(m.wrist.tilt_limit()));
}

TEST(FaultMission, NoFalseAlarmOnNavigationGradeSensorsAcrossSeeds) {
  // The reduced version of scenarios/studies/fault_false_alarm.sweep.yaml (200 rows in docs/faults.md).
  for (const char* preset : {"fig8_dock_plus90", "fig11_path"}) {
    for (int seed = 101; seed <= 103; ++seed) {
      const ScenarioParams p = LoadPreset(preset, {"sensors.profile=mems_nav", "sensors.seed=" + std::to_string(seed)});
      const RunResult r = RunScenario(ScenarioModel::Build(p), nullptr);
      EXPECT_EQ(r.fault.drive, 0) << preset << " seed " << seed << " " << r.fault.kind << " at " << r.fault.time;
      // No test stayed beyond its threshold for its persistence time (1 would decide a fault).
      EXPECT_LT(r.fault.peak_runaway_time, 1.0);
      EXPECT_LT(r.fault.peak_stuck_time, 1.0);
      EXPECT_LT(r.fault.peak_weak_time, 1.0);
      EXPECT_GT(r.fault.peak_weak, 0.0) << "the weak-drive test must have run";
    }
  }
}

TEST(FaultMission, ACurrentStrongerThanTheVehicleEndsTheDockingAsAFailureWithoutHanging) {
  // A steady 2 m/s along X0: the vehicle cannot hold the dock point against it (it is swept away).
  // 100 s of the 400 s mission keep the sanitizer build fast; the drift is plain by then.
  const ScenarioParams p = LoadPreset("fig8_dock_free", {"environment.current=[2, 0, 0]", "simulation.duration=100"});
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
  // left from the approach, in still water. Re-approaching from P1 only (reapproach_length 0, the
  // 2.5 m braking leg) a preset final heading fails after its re-approaches, and the message may
  // not blame a current. (With the default 25 m re-approach it docks:
  // Missions.OnThePaperGeometryEveryPresetDockingHoldsTheTighterBound.)
  for (const char* preset : {"fig8_dock_plus90", "fig8_dock_minus90"}) {
    const std::string m = FailureOf(preset, {"mission.dock.approach_length=0", "mission.dock.reapproach_length=0"});
    EXPECT_NE(m.find("no water current"), std::string::npos) << m;
    EXPECT_EQ(m.find("the estimated water current across the axis is"), std::string::npos) << m;
    EXPECT_EQ(m.find("final heading"), std::string::npos) << m;
  }
}

TEST(DockingFailureText, ACrossCurrentIsNamedWithItsEstimateAndThePresetHeading) {
  // Flown on past the prediction (final_heading_policy attempt; by default it is refused on the
  // braking leg, DockingInACurrent.*), the stop at P0 fails naming the current.
  for (const char* profile : {"ideal", "mems_nav"}) {
    const std::string m =
        FailureOf("fig8_dock_plus90", {"environment.current=[0.1, 0, 0]", std::string("sensors.profile=") + profile,
                                       "mission.dock.final_heading_policy=attempt"});
    EXPECT_NE(m.find("the estimated water current across the axis is"), std::string::npos) << m;
    EXPECT_NE(m.find("not with the final heading 90.0 deg"), std::string::npos) << m;
    EXPECT_EQ(m.find("no water current"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace swan

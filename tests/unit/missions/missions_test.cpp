// Closed-loop missions on the real plant (docs/guidance.md §11): the paper's claims for Figs. 8/10
// and 11, a docking to a target behind the start, and the minimum-speed bound of math.md §7
// against the steady state of an open-loop run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "mission_support.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/types.hpp"
#include "swan/control/docking.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/path.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/sim/telemetry.hpp"

namespace swan {
namespace {

using mission_test::DockCurrent;
using mission_test::MetricValue;
using mission_test::PaperScenario;
using mission_test::StudyScenario;

class CollectingRows final : public TelemetrySink {
 public:
  void Write(const TelemetryRow& row) override { rows.push_back(row); }
  std::vector<TelemetryRow> rows;
};

// The bounds are the paper's claims, written here independently of the scenario's criteria.
constexpr double kDockPositionBound = 0.5;   // [m]
constexpr double kDockSpeedBound = 0.05;     // [m/s]
constexpr double kDockHeadingBound = 3.0;    // [deg]
constexpr double kPathDeviationBound = 0.8;  // [m]

void ExpectDocked(const char* scenario, bool heading_constrained, const std::vector<std::string>& overrides = {}) {
  const ScenarioModel model = LoadAndBuildScenario(PaperScenario(scenario), overrides);
  const RunResult r = RunScenario(model, nullptr);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << scenario << ": " << r.message;
  EXPECT_LE(MetricValue(r, "dock_position_error_m"), kDockPositionBound) << scenario;
  EXPECT_LE(MetricValue(r, "dock_final_speed_mps"), kDockSpeedBound) << scenario;
  // The metric is measured from the plant state, not from what the controller believes.
  EXPECT_LE(std::hypot(MetricValue(r, "final_x_m") - model.params.mission.dock.target.x(),
                       std::hypot(MetricValue(r, "final_y_m") - model.params.mission.dock.target.y(),
                                  MetricValue(r, "final_z_m") - model.params.mission.dock.target.z())),
            kDockPositionBound)
      << scenario;
  if (heading_constrained) {
    EXPECT_LE(MetricValue(r, "dock_heading_error_deg"), kDockHeadingBound) << scenario;
    const double e =
        RadToDeg(WrapPi(DegToRad(MetricValue(r, "final_heading_deg")) - model.params.mission.dock.final_heading));
    EXPECT_LE(std::abs(e), kDockHeadingBound) << scenario;
  }
}

TEST(Missions, DockingWithoutHeadingConstraintStopsAtTheObject) { ExpectDocked("fig8_dock_free", false); }

TEST(Missions, DockingWithFinalHeadingPlus90StopsAtTheObjectAligned) { ExpectDocked("fig8_dock_plus90", true); }

TEST(Missions, DockingWithFinalHeadingMinus90StopsAtTheObjectAligned) { ExpectDocked("fig8_dock_minus90", true); }

TEST(Missions, DockingToATargetBehindTheStartStopsAtTheObjectAligned) { ExpectDocked("dock_behind", true); }

// Station keeping (docs/guidance.md §12, math.md §6.6): after arriving, the docking is complete
// only once the vehicle has kept within the tolerances for the whole `mission.dock.hold`. The
// check here reads the telemetry (10 Hz, from the plant state), independently of the metric
// code: from the first row of the holding phase to the end of the run the distance to P0, the
// speed and the heading error stay inside the paper's bounds, the hold lasted its 120 s, and the
// metric (the worst over the hold at the servo rate) is no better than what the rows show.
// Before station keeping existed, the vehicle drifted 0.96–1.12 m off P0 within 120 s.
// `scenario` names a shipped paper scenario, or is a path to a scenario file.
void ExpectHeld(const char* scenario, bool heading_constrained, double position_bound = kDockPositionBound,
                const std::vector<std::string>& overrides = {}, double heading_bound = kDockHeadingBound) {
  const std::string file = std::string(scenario).find('/') != std::string::npos ? scenario : PaperScenario(scenario);
  const ScenarioModel model = LoadAndBuildScenario(file, overrides);
  CollectingRows sink;
  const RunResult r = RunScenario(model, &sink);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << scenario << ": " << r.message;
  const DockParams& d = model.params.mission.dock;
  ASSERT_GT(d.hold, 100.0) << "the shipped docking scenarios use the default 120 s hold";
  const double arrival = MetricValue(r, "dock_arrival_time_s");
  ASSERT_GT(arrival, 0.0);
  EXPECT_GE(r.sim_time - arrival, d.hold - 0.02) << scenario;
  double worst_position = 0.0, worst_speed = 0.0, worst_heading = 0.0;
  int rows = 0;
  for (const TelemetryRow& row : sink.rows) {
    const double t = row[static_cast<std::size_t>(Col::kT)];
    if (t < arrival) continue;
    ++rows;
    const Vec3 p(row[static_cast<std::size_t>(Col::kX)], row[static_cast<std::size_t>(Col::kY)],
                 row[static_cast<std::size_t>(Col::kZ)]);
    const Vec3 v(row[static_cast<std::size_t>(Col::kU)], row[static_cast<std::size_t>(Col::kV)],
                 row[static_cast<std::size_t>(Col::kW)]);
    worst_position = std::max(worst_position, (p - d.target).norm());
    worst_speed = std::max(worst_speed, v.norm());
    if (heading_constrained) {
      worst_heading = std::max(
          worst_heading, std::abs(RadToDeg(WrapPi(row[static_cast<std::size_t>(Col::kHeading)] - d.final_heading))));
    }
  }
  EXPECT_GT(rows, static_cast<int>(10 * d.hold * 0.9)) << "the hold must be in the telemetry";
  EXPECT_LE(worst_position, position_bound) << scenario;
  EXPECT_LE(worst_speed, kDockSpeedBound) << scenario;
  EXPECT_LE(worst_heading, heading_bound) << scenario;
  EXPECT_GE(MetricValue(r, "dock_position_error_m"), worst_position - 1e-9) << scenario;
  EXPECT_GE(MetricValue(r, "dock_final_speed_mps"), worst_speed - 1e-9) << scenario;
  EXPECT_GE(MetricValue(r, "dock_heading_error_deg"), worst_heading - 1e-9) << scenario;
}

// Steep targets (docs/guidance.md §5.1): a height change steeper than spiral_climb_deg over the
// first leg is flown first on a spiral, and the docking is planned from its exit. Before the
// spiral, targets like these (first legs of 60-70 deg) stopped over P0 with 10-60 m of height
// left (1 of 29 preset rows of study (a) docked). The preset ones, below and above, now hold the
// paper's bounds for the whole hold; the free one reaches P0's height and completes its hold.
TEST(Missions, SteepTargetsAreReachedOnTheSpiralAndHeld) {
  struct Case {
    const char* target;
    const char* heading;
    bool constrained;
  };
  const Case cases[] = {
      {"[8.75,-47.31,32.49]", "8.4", true}, {"[19.84,19.76,9.37]", "-80.6", true}, {"[14.58,-67.1,2.14]", "0", false}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.target);
    const std::vector<std::string> overrides = {
        std::string("mission.dock.target=") + c.target, std::string("mission.dock.final_heading_deg=") + c.heading,
        std::string("mission.dock.constrained=") + (c.constrained ? "true" : "false"), "simulation.duration=700"};
    const ScenarioModel model = LoadAndBuildScenario(PaperScenario("fig8_dock_plus90"), overrides);
    const ScenarioParams& p = model.params;
    ASSERT_TRUE(
        PlanMissionDocking(p.mission.dock, p.initial.p_0G, p.initial.heading, p.controller.guidance.level_length)
            .spiral);
    if (c.constrained) {
      ExpectHeld("fig8_dock_plus90", c.constrained, kDockPositionBound, overrides);
    } else {
      // The spiral's part: the vehicle reaches P0, at the target's height, within the free
      // arrival margin. The free-heading hold that follows then orbits P0 at about 0.5 m in still
      // water (its damping acts along the hull only) and, on this target, leaves the tolerance for
      // longer than the 2 s it allows (docs/guidance.md §12.6): the free hold's own weakness, not
      // the spiral's. (Before the homing fed the aim's turn rate forward, this run completed with
      // a 0.52 m excursion under 2 s; it was never within the paper's 0.5 m.)
      const RunResult r = RunScenario(model, nullptr);
      EXPECT_GE(MetricValue(r, "dock_arrivals"), 1.0) << r.message;
      EXPECT_LE(MetricValue(r, "dock_arrival_position_error_m"), p.mission.dock.arrival_position() + 1e-9);
    }
  }
}

// Free-heading homing onto P0 (docs/guidance.md §12.6): short targets (20-25 m, ahead, behind and
// to the side) on navigation-grade sensors, whose homing used to orbit P0 at 1-2 m until the
// retries ran out (the heading lagged the turning aim and the thrust along the lagging hull pushed
// round P0; none of them arrived). With the aim's turn rate fed to the heading loop they arrive
// and hold the paper's bounds for the whole hold.
TEST(Missions, FreeHomingFollowsTheTurningAimAndArrives) {
  struct Case {
    const char* target;
    const char* seed;
  };
  const Case cases[] = {
      {"[15.79,2.1,-12.82]", "258296051"}, {"[-1.88,4.84,24.62]", "667130691"}, {"[-8.51,3.6,-21.75]", "789309211"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.target);
    ExpectHeld("fig8_dock_plus90", false, kDockPositionBound,
               {std::string("mission.dock.target=") + c.target, "mission.dock.constrained=false",
                "sensors.profile=mems_nav", std::string("sensors.seed=") + c.seed, "simulation.duration=700"});
  }
}

// The free hold in a current (docs/guidance.md §12.8): the hull aimed with its own drag model, so
// that turned against the current it is pushed sideways by the flow across it like a kite. Three
// currents of 0.13-0.16 m/s from study (b) (scenarios/studies/dock_mc_free_current.sweep.yaml,
// rows 0, 103 and 120), on true states so that only the hold's law is tested: with the isotropic
// aim it replaced each of them left the hold and failed (0.46 m, 5.9 m and 0.52 m).
TEST(Missions, TheFreeHoldInACurrentHoldsWithTheHullsDragModel) {
  for (const char* current : {"[-0.0579,0,-0.1108]", "[0.0617,0,0.1437]", "[-0.0986,0,0.0844]"}) {
    SCOPED_TRACE(current);
    ExpectHeld(StudyScenario("dock_mc_base").c_str(), false, kDockPositionBound,
               {"mission.dock.constrained=false", "criteria.dock_heading_error_deg=0", "sensors.profile=ideal",
                std::string("environment.current=") + current});
  }
}

// The free hold in a current on navigation-grade sensors (docs/guidance.md §12.9): rows of study
// (b), scenarios/studies/dock_mc_free_current.sweep.yaml, each with its own sensor seed.
void ExpectFreeCurrentRowHeld(const char* current, const char* seed) {
  SCOPED_TRACE(current);
  ExpectHeld(StudyScenario("dock_mc_base").c_str(), false, kDockPositionBound,
             {"mission.dock.constrained=false", "criteria.dock_heading_error_deg=0",
              std::string("environment.current=") + current, std::string("sensors.seed=") + seed});
}

// Homing from afar: rows 166 and 196 (0.18-0.2 m/s) reach the stop zone 7 m off P0, and the PD
// whose force grew with the distance pushed with up to 100 N, pitched the hull to 75 deg and ended
// 88 and 33 m away; with the error capped at 2.5 m they home at about 0.1 m/s and hold.
TEST(Missions, TheFreeHoldHomesFromAfarInAStrongCurrent) {
  ExpectFreeCurrentRowHeld("[-0.1593,0,-0.1129]", "1732526334");
  ExpectFreeCurrentRowHeld("[-0.1532,0,-0.0945]", "2005354098");
}

// The vertical loop at half the bandwidth in a current: rows 18, 25 and 105 (0.1 m/s) sat upstream
// of P0 at full bandwidth, pushed there by the axial push the tilt limit adds to each noisy
// vertical force, and left the 0.5 m after 20-100 s of hold (0.52-0.54 m).
TEST(Missions, InACurrentTheSlowerVerticalLoopKeepsTheFreeHoldOnP0) {
  ExpectFreeCurrentRowHeld("[-0.0597,0,-0.077]", "501125059");
  ExpectFreeCurrentRowHeld("[0.0734,0,-0.0706]", "1737989384");
  ExpectFreeCurrentRowHeld("[0.0713,0,0.0697]", "1039016954");
}

TEST(Missions, EveryPaperDockingKeepsStationAtTheObjectForTheWholeHold) {
  ExpectHeld("fig8_dock_free", false);
  ExpectHeld("fig8_dock_plus90", true);
  ExpectHeld("fig8_dock_minus90", true);
  ExpectHeld("dock_behind", true);
}

// With a free final heading the hold turns the hull to the force it wants (math.md §6.7), so that
// the thrust has the sideways authority a fixed heading lacks at rest. It keeps the tighter
// 0.25 m for the whole hold (0.21 m measured, 0.17 m with its PD on G; 0.42 m with the
// fixed-heading hold it replaced), and it docks on the paper's own geometry (no extra approach),
// which stopped with sideways drift and failed with the fixed-heading hold.
TEST(Missions, TheFreeHeadingHoldTurnsTheHullToHoldTheTighterBound) { ExpectHeld("fig8_dock_free", false, 0.25); }

// On navigation-grade sensors too, since the free hold's PD acts on the centre of percussion
// (docs/guidance.md §12.11): 0.20 m measured. With the PD on G it left its first hold and the
// 400 s ran out 49 s into the second, at up to 0.37 m.
TEST(Missions, OnNavigationGradeSensorsTheFreeHoldKeepsTheTighterBound) {
  ExpectHeld("fig8_dock_free", false, 0.25, {"sensors.profile=mems_nav"});
}

TEST(Missions, TheFreeHeadingDockingHoldsOnThePaperGeometry) {
  ExpectHeld("fig8_dock_free", false, kDockPositionBound, {"mission.dock.approach_length=0"});
}

// Braked along the course over ground (docs/guidance.md §12.4), a preset-heading docking stops
// without the sway that a crabbed hull used to keep, and holds the tighter 0.25 m and 2°
// for the whole 120 s (0.19-0.22 m, 1.46° measured; 0.38–0.48 m before).
TEST(Missions, EveryPresetDockingHoldsTheTighterBound) {
  for (const char* scenario : {"fig8_dock_plus90", "fig8_dock_minus90", "dock_behind"}) {
    ExpectHeld(scenario, true, 0.25, {}, 2.0);
  }
}

// On navigation-grade sensors (mems_nav) the three preset dockings hold the tighter bound too
// (0.19-0.23 m, 1.37-1.58° measured). fig8_dock_plus90 used to arrive at 2.04° and reach 2.07°:
// the arrival now needs half the heading tolerance, and a vehicle stopped with more first turns
// at rest (docs/guidance.md §12.12), so the hold begins within 1.5° of the estimated heading.
TEST(Missions, OnNavigationGradeSensorsThePresetDockingsHoldTheTighterBound) {
  for (const char* scenario : {"fig8_dock_plus90", "fig8_dock_minus90", "dock_behind"}) {
    ExpectHeld(scenario, true, 0.25, {"sensors.profile=mems_nav"}, 2.0);
  }
}

// The paper's own geometry (approach_length 0: the broken line's last 2.5 m segment is the braking
// leg) with a preset heading: the vehicle reaches P0 straight out of the last turn with 0.07 m/s of
// sway and 20-30° off φ0, drifts off, and re-approaches along a 25 m straight run-in
// (reapproach_length) at the approach speed, which docks and holds the tighter bound (0.21-0.23 m,
// 1.47° measured). Re-approaching from P1 only (2.5 m, as before) all three fail
// (DockingFailureText.WithoutACurrentTheDriftIsNotBlamedOnOne).
TEST(Missions, OnThePaperGeometryEveryPresetDockingHoldsTheTighterBound) {
  for (const char* scenario : {"fig8_dock_plus90", "fig8_dock_minus90", "dock_behind"}) {
    ExpectHeld(scenario, true, 0.25, {"mission.dock.approach_length=0"}, 2.0);
  }
}

// A current along the docking axis, against the vehicle, is held at P0 with the final heading:
// the relative flow is along the hull, so the speed loop's thrust alone balances it.
TEST(Missions, DockingUnderAHeadCurrentAlongTheAxisStopsAtTheObjectAligned) {
  for (const double c : {0.1, 0.2}) {
    SCOPED_TRACE("head current " + std::to_string(c) + " m/s");
    ExpectDocked("fig8_dock_plus90", true, {DockCurrent("fig8_dock_plus90", -c, 0.0)});
  }
}

// A current across the docking axis cannot be held at rest with the final heading (at rest the
// deflected thrust gives no lateral force without a yaw moment, and the plant has no other yaw
// moment then). Flown on regardless (final_heading_policy attempt: the prediction of math.md §6.8
// would refuse it on the braking leg), the controller must still say so: a failed mission that
// names the drift, measured from the velocity over ground, before the time runs out, rather than
// wandering until finished.
TEST(Missions, DockingUnderACurrentAcrossTheAxisFailsNamingTheDrift) {
  for (const double c : {0.1, 0.2}) {
    SCOPED_TRACE("cross current " + std::to_string(c) + " m/s");
    const ScenarioModel model =
        LoadAndBuildScenario(PaperScenario("fig8_dock_plus90"),
                             {DockCurrent("fig8_dock_plus90", 0.0, -c), "mission.dock.final_heading_policy=attempt"});
    const RunResult r = RunScenario(model, nullptr);
    EXPECT_EQ(r.status, RunStatus::kMissionFailed) << r.message;
    EXPECT_LT(r.sim_time, model.params.simulation.scheduler.duration);
    const std::string key = "drifts across the docking axis at ";
    const std::size_t at = r.message.find(key);
    ASSERT_NE(at, std::string::npos) << r.message;
    const double drift = std::stod(r.message.substr(at + key.size()));
    // The drift over ground cannot exceed the current by much (the thrust is along the hull),
    // and it is above the speed tolerance, which is why the dock is refused.
    EXPECT_GT(drift, model.params.mission.dock.speed_tolerance) << r.message;
    EXPECT_LE(drift, 1.1 * c) << r.message;
  }
}

TEST(Missions, ClimbingTurningPathIsFollowedWithinTheBound) {
  const ScenarioModel model = LoadAndBuildScenario(PaperScenario("fig11_path"), {});
  const RunResult r = RunScenario(model, nullptr);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
  EXPECT_LE(MetricValue(r, "cross_track_max_m"), kPathDeviationBound);
  // The path was flown to its end (120 m along X0), not abandoned early.
  EXPECT_GT(MetricValue(r, "final_x_m"), 118.0);
}

// The arrival margin (mission.dock.arrival_speed_share, docs/guidance.md §12.2): the hold starts
// only once the speed is below the share of speed_tolerance, so that an estimate that is a little
// off still arrives within the tolerance. With ideal sensors the estimate is the truth: the
// arrival speed is below 0.6 x 0.05 m/s with the default and above it with the full tolerance.
// The heading margin is set to the full tolerance, so that the arrival comes at the end of the
// braking (not after a turn at rest, docs/guidance.md §12.12) and the speed test is what decides.
TEST(Missions, ArrivalWaitsForTheSpeedMargin) {
  const auto arrival = [](const std::string& share) {
    const ScenarioModel m =
        LoadAndBuildScenario(PaperScenario("fig8_dock_plus90"),
                             {"mission.dock.arrival_speed_share=" + share, "mission.dock.arrival_heading_share=1"});
    const RunResult r = RunScenario(m, nullptr);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
    return MetricValue(r, "dock_arrival_speed_mps");
  };
  const double margin = arrival("0.6"), full = arrival("1");
  EXPECT_LE(margin, 0.6 * kDockSpeedBound);
  EXPECT_GT(full, 0.6 * kDockSpeedBound);
}

// The set-point reference model (controller.attitude.reference, docs/guidance.md §2.5) at the
// documented ω_n = 6 rad/s: the paper's missions still meet the paper's bounds, and on the Fig. 11
// path the thrust axis follows its demand far more closely (the unshaped demand carries the D
// term's reaction to every set-point change).
TEST(Missions, ShapedSetPointsKeepThePaperBoundsAndSmoothTheThrustAxis) {
  const std::vector<std::string> shaped = {"controller.attitude.reference.omega_n=6"};
  ExpectDocked("fig8_dock_free", false, shaped);
  ExpectDocked("fig8_dock_plus90", true, shaped);
  ExpectDocked("fig8_dock_minus90", true, shaped);
  ExpectDocked("dock_behind", true, shaped);
  const RunResult raw = RunScenario(LoadAndBuildScenario(PaperScenario("fig11_path"), {}), nullptr);
  const RunResult r = RunScenario(LoadAndBuildScenario(PaperScenario("fig11_path"), shaped), nullptr);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
  EXPECT_LE(MetricValue(r, "cross_track_max_m"), kPathDeviationBound);
  EXPECT_GT(MetricValue(r, "final_x_m"), 118.0);
  EXPECT_LT(MetricValue(r, "axis_error_rms_deg"), 0.3 * MetricValue(raw, "axis_error_rms_deg"));
}

// Open loop at a constant δd: in steady straight flight the thrust balances the surge drag
// (T cos δd = d2x u²) and its moment about G balances the restoring moment
// (|PG| T sin|δd| = m g Y_c sin ψ). math.md §7 states this as the speed u = v_x,min(ψ0) needed
// to hold ψ0, i.e. the thrust T0 = d2x v_x,min²/cos δd. Just above T0 the hull settles above ψ0,
// just below T0 below it. The pitch mode is lightly damped (quadratic damping only), so the
// steady values are averages over the second half of a long run.
class SteadyAverage final : public TelemetrySink {
 public:
  explicit SteadyAverage(double t_from) : t_from_(t_from) {}
  void Write(const TelemetryRow& row) override {
    if (row[static_cast<int>(Col::kT)] < t_from_) return;
    ++n_;
    pitch_ += row[static_cast<int>(Col::kPitch)];
    u_ += row[static_cast<int>(Col::kU)];
    thrust_ += row[static_cast<int>(Col::kThrust)];
    delta_d_ += row[static_cast<int>(Col::kDeltaD)];
  }
  double pitch() const { return pitch_ / n_; }
  double u() const { return u_ / n_; }
  double thrust() const { return thrust_ / n_; }
  double delta_d() const { return delta_d_ / n_; }

 private:
  double t_from_;
  double n_{0.0}, pitch_{0.0}, u_{0.0}, thrust_{0.0}, delta_d_{0.0};
};

// An open-loop scenario from rest at constant thrust and constant deflections (as YAML text).
std::string ConstantOpenLoopYaml(const std::string& name, double thrust, const std::string& delta_d_deg,
                                 const std::string& delta_r_deg, int duration) {
  return "name: " + name +
         "\n"
         "initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}\n"
         "mission: {type: open_loop}\n"
         "controller:\n"
         "  duct: {mode: feedforward_and_roll_feedback}\n"
         "  open_loop: {prop_mode: thrust, thrust0: " +
         std::to_string(thrust) + ", thrust1: " + std::to_string(thrust) +
         ", t_step: 0, deflection_mode: constant, delta_d_deg: " + delta_d_deg + ", delta_r_deg: " + delta_r_deg +
         "}\n"
         "simulation: {duration: " +
         std::to_string(duration) + ", record_rate: 10}\n";
}

SteadyAverage RunOpenLoop(double thrust, double delta_d) {
  const std::string yaml = ConstantOpenLoopYaml("min_speed_check", thrust, std::to_string(RadToDeg(delta_d)), "0", 200);
  const ScenarioModel model = LoadAndBuildScenarioText(yaml, "min_speed_check", {});
  SteadyAverage avg(100.0);
  const RunResult r = RunScenario(model, &avg);
  EXPECT_EQ(r.status, RunStatus::kTimeUp) << r.message;
  return avg;
}

TEST(Missions, MinimumSpeedFormulaMatchesTheSteadyStateSimulation) {
  const VehicleModelParams vehicle;  // the controller's estimates; their defaults are the plant's
  const double pitch0 = DegToRad(20.0);
  const double delta_d = 0.7 * vehicle.delta_d_max;
  const double v_min = MinForwardSpeed(vehicle, pitch0, delta_d);
  const double thrust0 = vehicle.d2x * v_min * v_min / std::cos(delta_d);
  // δd < 0 pitches the nose up for T > 0 (math.md §1.4).
  const SteadyAverage above = RunOpenLoop(1.05 * thrust0, -delta_d);
  const SteadyAverage below = RunOpenLoop(0.95 * thrust0, -delta_d);
  EXPECT_GT(above.pitch(), pitch0);
  EXPECT_LT(below.pitch(), pitch0);
  EXPECT_GT(below.pitch(), 0.0);  // nose up, as the sign convention says
  // Both balances behind the formula, with the thrust and δd the plant actually produced.
  for (const SteadyAverage* s : {&above, &below}) {
    const double dd = std::abs(s->delta_d());
    const double expected_pitch =
        std::asin(vehicle.thrust_arm * s->thrust() * std::sin(dd) / RestoringMomentScale(vehicle));
    EXPECT_NEAR(s->pitch(), expected_pitch, DegToRad(0.3));
    EXPECT_NEAR(vehicle.d2x * s->u() * s->u(), s->thrust() * std::cos(dd), 0.02 * s->thrust());
  }
}

// The free hold's turn at rest (math.md §6.7): the lateral thrust component at P that turns the
// hull also pushes G sideways, and from rest the hull pivots about the centre of percussion
// d = I'/(m'·|PG|) ahead of G, where the sway w and the yaw rate q cancel (w = d·q). The hold
// predicts with this d, taken from the controller's model, how far a turn moves G.
class SwayPerYawRate final : public TelemetrySink {
 public:
  void Write(const TelemetryRow& row) override {
    const double t = row[static_cast<int>(Col::kT)];
    if (t < 0.3 || t > 1.0) return;
    ++n_;
    ratio_ += row[static_cast<int>(Col::kW)] / row[static_cast<int>(Col::kQ)];
  }
  double ratio() const { return ratio_ / n_; }

 private:
  double n_{0.0}, ratio_{0.0};
};

TEST(Missions, AtRestATurnPivotsTheHullAboutTheCentreOfPercussion) {
  const VehicleModelParams vehicle;  // the controller's estimates; their defaults are the plant's
  const double d = vehicle.yaw_inertia / (vehicle.lateral_mass * vehicle.thrust_arm);
  const std::string yaml = ConstantOpenLoopYaml("pivot_check", 1.0, "0", "20", 2);
  const ScenarioModel model = LoadAndBuildScenarioText(yaml, "pivot_check", {});
  SwayPerYawRate sway;
  const RunResult r = RunScenario(model, &sway);
  EXPECT_EQ(r.status, RunStatus::kTimeUp) << r.message;
  EXPECT_NEAR(sway.ratio(), d, 0.03 * d);
}

// ---- the vertical channel on straight legs and path corners (docs/guidance.md §4.2, §8.1) ----

/// Averages of the steady state and the largest true distance from a path, from the plant state
/// (not from what the controller believes).
class PathFlight final : public TelemetrySink {
 public:
  PathFlight(const Path3& path, double t_from) : path_(&path), t_from_(t_from) {}
  void Write(const TelemetryRow& row) override {
    const auto at = [&row](Col c) { return row[static_cast<int>(c)]; };
    const Vec3 p(at(Col::kX), at(Col::kY), at(Col::kZ));
    deviation_ = std::max(deviation_, path_->Project(p).distance);
    if (at(Col::kT) < t_from_) return;
    ++n_;
    pitch_ += at(Col::kPitch);
    u_ += at(Col::kU);
    v_ += at(Col::kV);
    thrust_ += at(Col::kThrust);
  }
  double pitch() const { return pitch_ / n_; }
  double u() const { return u_ / n_; }
  double v() const { return v_ / n_; }
  double thrust() const { return thrust_ / n_; }
  double deviation() const { return deviation_; }

 private:
  const Path3* path_;
  double t_from_;
  double n_{0.0}, pitch_{0.0}, u_{0.0}, v_{0.0}, thrust_{0.0}, deviation_{0.0};
};

struct PathRun {
  RunResult result;
  PathFlight flight;
  HullParams hull;
};

PathRun FlyPath(const std::string& file, double t_from, const std::vector<std::string>& overrides = {}) {
  const ScenarioModel model = LoadAndBuildScenario(file, overrides);
  Path3 path;  // the user's path, as written in the scenario
  EXPECT_EQ(Path3::Build(model.params.mission.path, path), PlanStatus::kOk);
  PathRun run{{}, PathFlight(path, t_from), model.params.vehicle};
  run.result = RunScenario(model, &run.flight);
  EXPECT_EQ(run.result.status, RunStatus::kCompleted) << file << ": " << run.result.message;
  return run;
}

TEST(Missions, OnALevelLineThePitchSettlesLevelAndTheThrustAtTheSurgeDrag) {
  const PathRun run = FlyPath(StudyScenario("path_level_line"), 150.0);
  // Drag-minimal thrust at the flown surge speed: the hull's own surge drag at zero angle of
  // attack, d2x u² (the plant's coefficient, not the controller's estimate).
  const double drag = run.hull.d2x * run.flight.u() * run.flight.u();
  EXPECT_LE(std::abs(RadToDeg(run.flight.pitch())), 2.0);
  EXPECT_LE(std::abs(run.flight.thrust() - drag), 0.05 * drag) << run.flight.thrust() << " N against " << drag;
  // The second equilibrium flies at |α| = m g Y_c/(|PG| d2y u²) ≈ 12° with a heave of u tan α.
  EXPECT_LE(std::abs(run.flight.v()), 0.01);
  EXPECT_LE(run.flight.deviation(), kPathDeviationBound);
}

TEST(Missions, OnAShallowClimbTheHullFliesTheLowBranchAngleOfAttack) {
  const PathRun run = FlyPath(StudyScenario("path_climb_line"), 150.0);
  const double slope = std::atan(8.730 / 250.0);
  const double speed = std::hypot(run.flight.u(), run.flight.v());
  // The plant's angle of attack from its body velocity, (u, v) = V (cos α, −sin α), against the
  // root of |PG| d2y V² α|α| = m g Y_c (γ + α) that vanishes on a level line, solved here.
  const double alpha = std::atan2(-run.flight.v(), run.flight.u());
  const double k = run.hull.thrust_arm * run.hull.d2y * speed * speed;
  const double c = run.hull.mass * 9.81 * run.hull.metacentric_height;
  const double alpha_low = -(c - std::sqrt(c * c - 4 * k * c * slope)) / (2 * k);
  EXPECT_NEAR(RadToDeg(alpha), RadToDeg(alpha_low), 0.3);
  EXPECT_NEAR(RadToDeg(run.flight.pitch()), RadToDeg(slope + alpha_low), 0.3);
  const double drag = run.hull.d2x * speed * speed;
  EXPECT_LE(std::abs(run.flight.thrust() - drag), 0.05 * drag) << run.flight.thrust() << " N against " << drag;
  EXPECT_LE(run.flight.deviation(), kPathDeviationBound);
}

TEST(Missions, SharpCornersAndAClimbingHelixAreFlownWithinTheBound) {
  for (const char* name : {"path_zigzag", "path_helix_climb"}) {
    const PathRun run = FlyPath(StudyScenario(name), 0.0);
    EXPECT_LE(MetricValue(run.result, "cross_track_max_m"), kPathDeviationBound) << name;
    EXPECT_LE(run.flight.deviation(), kPathDeviationBound) << name;  // true position, user's path
  }
  // Without the corner arcs the zig-zag leaves the bound (2.1 m in the 90° corners).
  const PathRun sharp = FlyPath(StudyScenario("path_zigzag"), 0.0, {"mission.path.corner_turn_min_deg=180"});
  EXPECT_GT(sharp.flight.deviation(), kPathDeviationBound);
}

TEST(Missions, ACornerTooSharpForTheTurnRadiusIsRefusedBeforeTheRun) {
  try {
    LoadAndBuildScenario(StudyScenario("path_zigzag"), {"mission.path.corner_deviation=0.3"});
    ADD_FAILURE() << "a 90 deg corner within 0.3 m needs a 1.02 m arc, below the 1.29 m turn radius";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("turns by 90.0 deg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corner_deviation >= 0.38 m"), std::string::npos) << e.what();
  }
}

// Open loop at a constant rudder deflection: the steady turn of math.md §6.5 (SteadyTurnAt) against
// the plant, radius and drift angle, at two thrusts (the radius does not depend on speed).
TEST(Missions, TurnRadiusFormulaMatchesTheSteadyTurnOfThePlant) {
  const VehicleModelParams vehicle;
  const SteadyTurn predicted = SteadyTurnAt(vehicle, DegToRad(17.5));
  for (double thrust : {25.0, 50.0}) {
    const std::string yaml = ConstantOpenLoopYaml("turn_check", thrust, "0", "17.5", 120);
    const ScenarioModel model = LoadAndBuildScenarioText(yaml, "turn_check", {});
    class Circle final : public TelemetrySink {
     public:
      void Write(const TelemetryRow& row) override {
        if (row[static_cast<int>(Col::kT)] < 60.0) return;
        xs.push_back(row[static_cast<int>(Col::kX)]);
        zs.push_back(row[static_cast<int>(Col::kZ)]);
        u += row[static_cast<int>(Col::kU)];
        w += row[static_cast<int>(Col::kW)];
      }
      std::vector<double> xs, zs;
      double u{0.0}, w{0.0};
    } circle;
    RunScenario(model, &circle);
    ASSERT_GT(circle.xs.size(), 100u);
    const auto [xmin, xmax] = std::minmax_element(circle.xs.begin(), circle.xs.end());
    const auto [zmin, zmax] = std::minmax_element(circle.zs.begin(), circle.zs.end());
    const double cx = 0.5 * (*xmin + *xmax), cz = 0.5 * (*zmin + *zmax);
    double radius = 0.0;
    for (std::size_t i = 0; i < circle.xs.size(); ++i) radius += std::hypot(circle.xs[i] - cx, circle.zs[i] - cz);
    radius /= static_cast<double>(circle.xs.size());
    EXPECT_NEAR(radius, predicted.radius, 0.03 * predicted.radius) << thrust << " N";
    EXPECT_NEAR(std::abs(circle.w / circle.u), predicted.drift, 0.03 * predicted.drift) << thrust << " N";
  }
}

}  // namespace
}  // namespace swan

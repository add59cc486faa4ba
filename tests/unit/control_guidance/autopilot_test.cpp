// Autopilot smoke tests on a toy vehicle written here (not the simulator): surge with quadratic
// drag, yaw and pitch driven by the thrust moment |PG|·T (math.md §1.4) with quadratic rotational
// damping and the metacentric restoring moment, kinematics along the body axis (no sway/heave).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>

#include "swan/common/rotation.hpp"
#include "swan/control/autopilot.hpp"

#include "support/allocation_counter.hpp"  // replaces operator new in this binary

using swan::testing::AllocationCount;

namespace swan {
namespace {

struct ToyVehicle {
  Vec3 p{Vec3::Zero()};
  double u{0.0}, heading{0.0}, pitch{0.0}, yaw_rate{0.0}, pitch_rate{0.0};

  SensorData Sense(double t) const {
    SensorData s;
    s.t = t;
    s.p_0G = p;
    s.v_b = Vec3(u, 0, 0);
    s.heading = heading;
    s.pitch = pitch;
    s.w_b = Vec3(0, yaw_rate, pitch_rate);
    return s;
  }
  // Thrust T along t_b (math.md §1.4): M_y = l T cos δd sin δr, M_z = −l T sin δd.
  void Step(double thrust, const Deflection& d, double dt) {
    const double l = 0.6, j = 14.8, mass = 85.3, d2x = 25.0, d_rot = 8.6, w_yc = 15.7;
    const double m_y = l * thrust * std::cos(d.delta_d) * std::sin(d.delta_r);
    const double m_z = -l * thrust * std::sin(d.delta_d);
    u += dt * (thrust * std::cos(d.delta_d) * std::cos(d.delta_r) - d2x * u * std::abs(u)) / mass;
    yaw_rate += dt * (m_y - d_rot * yaw_rate * std::abs(yaw_rate)) / j;
    pitch_rate += dt * (m_z - w_yc * std::sin(pitch) - d_rot * pitch_rate * std::abs(pitch_rate)) / j;
    heading = WrapPi(heading + dt * yaw_rate / std::cos(pitch));
    pitch += dt * pitch_rate;
    p += dt * u * Vec3(std::cos(heading) * std::cos(pitch), std::sin(pitch), -std::sin(heading) * std::cos(pitch));
  }
};

struct RunResult {
  MissionState state{MissionState::kRunning};
  bool docked_seen{false};
  ToyVehicle at_completion;     // vehicle state on the step the mission completed
  double max_hold_offset{0.0};  // largest |p − P0| while holding [m]
  double t_end{0.0};
  ToyVehicle v;
  double max_cross_track_late{0.0};
  long allocations{0};
};

// The toy has no heave: its flight path is its pitch, so on level legs it keeps depth with the
// kinematic sign (nose up to climb). The real plant needs the opposite sign (docs/guidance.md §4.1).
GuidanceParams ToyGuidance() {
  GuidanceParams g;
  g.level_pitch_gain = -0.2;
  g.level_pitch_max = DegToRad(15.0);
  return g;
}

RunResult Fly(const MissionParams& m, double t_max, ToyVehicle v = {}) {
  Autopilot ap(AttitudeParams{}, SpeedParams{}, ToyGuidance(), m, VehicleModelParams{});
  const PlanReport r = ap.Start(v.Sense(0.0));
  EXPECT_EQ(r.status, PlanStatus::kOk) << r.message;
  RunResult out;
  const double dt = 0.01;
  const long before = AllocationCount();
  for (int k = 0; k * dt < t_max; ++k) {
    const AutopilotOutput o = ap.Update(v.Sense(k * dt), dt);
    // Thrust and deflection are applied directly (ideal servo and propeller).
    for (int i = 0; i < 5; ++i) v.Step(o.thrust_ref, o.deflection_ref, dt / 5);
    if (k * dt > 60.0 && o.phase == AutopilotPhase::kContour) {
      out.max_cross_track_late = std::max(out.max_cross_track_late, std::abs(o.cross_track));
    }
    if (o.state == MissionState::kComplete && !out.docked_seen) {
      out.docked_seen = true;
      out.at_completion = v;
    }
    if (o.phase == AutopilotPhase::kHolding) {
      out.max_hold_offset = std::max(out.max_hold_offset, (v.p - m.dock.target).norm());
    }
    out.state = o.state;
    out.t_end = k * dt;
    if (o.state != MissionState::kRunning && m.type != MissionType::kDock) break;
    if (o.state == MissionState::kComplete && o.phase == AutopilotPhase::kHolding && out.t_end > t_max - 1) break;
  }
  out.allocations = AllocationCount() - before;
  out.v = v;
  return out;
}

MissionParams Dock(DockMethod method, double phi0_deg, bool constrained = true) {
  MissionParams m;
  m.type = MissionType::kDock;
  m.dock.method = method;
  m.dock.final_heading = DegToRad(phi0_deg);
  m.dock.constrained = constrained;
  // The toy tests the planner, the legs and the braking: the mission completes on arrival. The
  // station keeping that follows (mission.dock.hold) needs the real plant's sway and heave and is
  // tested there (missions_test.cpp).
  m.dock.hold = 0.0;
  return m;
}

// Docking tolerances at the moment of completion, then position held (heading is not
// controllable at zero thrust, so it is not checked while holding).
void ExpectDocked(const RunResult& r, const MissionParams& m) {
  ASSERT_TRUE(r.docked_seen);
  EXPECT_EQ(r.state, MissionState::kComplete);
  const ToyVehicle& v = r.at_completion;
  EXPECT_LE((v.p - m.dock.target).norm(), m.dock.position_tolerance);
  EXPECT_LE(std::abs(v.u), m.dock.speed_tolerance);
  if (m.dock.constrained) {
    EXPECT_LE(std::abs(WrapPi(v.heading - m.dock.final_heading)), m.dock.heading_tolerance);
  }
  EXPECT_LE(r.max_hold_offset, m.dock.position_tolerance + 0.05);
}

TEST(AutopilotToy, DocksAtThePapersTargetWithTheBrokenLineAtPlus90) {
  const MissionParams m = Dock(DockMethod::kBrokenLine, 90.0);
  const RunResult r = Fly(m, 250.0);
  ExpectDocked(r, m);
  EXPECT_EQ(r.allocations, 0);
}

TEST(AutopilotToy, DocksWithTheCircleMethodAtMinus90) {
  const MissionParams m = Dock(DockMethod::kCircle, -90.0);
  ExpectDocked(Fly(m, 250.0), m);
}

TEST(AutopilotToy, DocksWithoutAHeadingConstraintInThePapersMode1) {
  const MissionParams m = Dock(DockMethod::kBrokenLine, 0.0, false);
  ExpectDocked(Fly(m, 200.0), m);
}

TEST(AutopilotToy, DocksFromAStartBehindAndCloseToTheTargetViaTheStagingPoint) {
  MissionParams m = Dock(DockMethod::kBrokenLine, 0.0);
  m.dock.target = Vec3(1.5, 0.0, 0.0);  // start 1.5 m behind P0 on its axis: no broken line closes
  m.dock.approach_length = 0.0;         // the paper's geometry (docs/guidance.md §11)
  ToyVehicle v;
  v.heading = kPi;  // facing away
  Autopilot probe(AttitudeParams{}, SpeedParams{}, GuidanceParams{}, m, VehicleModelParams{});
  static_cast<void>(probe.Start(v.Sense(0)));
  EXPECT_TRUE(probe.docking_plan().staged);
  const RunResult r = Fly(m, 300.0, v);
  ExpectDocked(r, m);
}

// A steady current across the docking axis on the toy (which, like the plant, has no lateral
// force at rest): the toy moves through the water along its body axis, and over ground with the
// current added. The autopilot must stop on the axis, see the drift over ground and fail with
// that reason, its drift estimate matching the current's cross-axis component.
TEST(AutopilotToy, ACurrentAcrossTheDockingAxisEndsTheDockingWithTheMeasuredDrift) {
  // The current is given to the autopilot as its estimate, and the docking is flown on although
  // it is predicted too strong to hold (final_heading_policy attempt; by default it would be
  // refused on the braking leg, math.md §6.8), so that the stop's drift monitor is what ends it.
  MissionParams m = Dock(DockMethod::kBrokenLine, 90.0);
  m.dock.final_heading_policy = FinalHeadingPolicy::kAttempt;
  const double c = 0.1;  // [m/s], along +X0, i.e. to the right of phi0 = 90 deg
  const Vec3 current(c, 0.0, 0.0);
  Autopilot ap(AttitudeParams{}, SpeedParams{}, ToyGuidance(), m, VehicleModelParams{});
  ToyVehicle v;
  auto sense = [&](double t) {
    SensorData s = v.Sense(t);
    const Vec3 dir(std::cos(v.heading) * std::cos(v.pitch), std::sin(v.pitch),
                   -std::sin(v.heading) * std::cos(v.pitch));
    s.v_b = RotationFromEuler({v.heading, v.pitch, 0.0}).transpose() * (v.u * dir + current);
    s.current_0 = current;
    return s;
  };
  ASSERT_EQ(ap.Start(sense(0.0)).status, PlanStatus::kOk);
  const double dt = 0.01;
  MissionState state = MissionState::kRunning;
  for (int k = 0; k * dt < 400.0 && state == MissionState::kRunning; ++k) {
    const AutopilotOutput o = ap.Update(sense(k * dt), dt);
    state = o.state;
    for (int i = 0; i < 5; ++i) {
      v.Step(o.thrust_ref, o.deflection_ref, dt / 5);
      v.p += (dt / 5) * current;
    }
  }
  EXPECT_EQ(state, MissionState::kFailed);
  EXPECT_NE(std::string(ap.failure_reason()).find("drifts across the docking axis"), std::string::npos)
      << ap.failure_reason();
  // The estimate is the filtered velocity over ground across the axis (the left normal of
  // phi0 = 90 deg is -X0): compare with the toy's own at the end, and with the current, which
  // bounds it (the toy's thrust along its axis can only take some of the drift away).
  const Vec3 dir(std::cos(v.heading) * std::cos(v.pitch), std::sin(v.pitch), -std::sin(v.heading) * std::cos(v.pitch));
  const double cross_now = -(v.u * dir + current).x();
  EXPECT_NEAR(ap.dock_drift(), cross_now, 0.01);
  EXPECT_LT(ap.dock_drift(), -m.dock.speed_tolerance);
  EXPECT_GE(ap.dock_drift(), -c - 1e-6);
  // It failed where it stopped, near P0, not somewhere on the way.
  EXPECT_LE((ToPlane(v.p) - ToPlane(m.dock.target)).norm(), 3.0 * m.dock.braking_length);
}

TEST(AutopilotToy, FollowsAClimbingHelixWithinAMetre) {
  MissionParams m;
  m.type = MissionType::kPath;
  m.path.kind = PathKind::kHelix;
  m.path.speed_mode = PathSpeedMode::kAlongPath;
  m.path.helix.centre = Vec3(0, 0, -15);  // start point (0, 0, 0), axis vertical
  m.path.helix.start_angle = -kPi / 2;    // start at ζ = −15 + ... below the centre in ζ
  m.path.helix.radius = 15.0;
  m.path.helix.climb_per_turn = 15.0;
  m.path.helix.turns = 1.5;
  m.path.speed = 1.2;  // a 9° climb needs 1.13 m/s (angle of attack included)
  const RunResult r = Fly(m, 400.0);
  EXPECT_EQ(r.state, MissionState::kComplete);
  EXPECT_LT(r.max_cross_track_late, 1.0);
}

TEST(AutopilotToy, AnInfeasiblePlanFailsAtStartAndCommandsNoThrust) {
  MissionParams m = Dock(DockMethod::kCircle, 0.0);
  m.dock.target = Vec3(2.5, 0.0, 5.0);  // left circle centre 2.2 m from the start
  m.dock.approach_length = 0.0;         // the paper's geometry (docs/guidance.md §11)
  m.dock.allow_staging = false;
  m.dock.turn = TurnRequest::kLeft;
  Autopilot ap(AttitudeParams{}, SpeedParams{}, GuidanceParams{}, m, VehicleModelParams{});
  const PlanReport r = ap.Start(ToyVehicle{}.Sense(0));
  EXPECT_EQ(r.status, PlanStatus::kStartInsideTurningCircle);
  EXPECT_NE(r.message.find("turning circle"), std::string::npos);
  const AutopilotOutput o = ap.Update(ToyVehicle{}.Sense(0.01), 0.01);
  EXPECT_EQ(o.state, MissionState::kFailed);
  EXPECT_EQ(o.thrust_ref, 0.0);
}

TEST(AutopilotToy, WaypointsAreVisitedInOrder) {
  MissionParams m;
  m.type = MissionType::kWaypoints;
  m.waypoints.points = {Vec3(20, 2, 0), Vec3(20, 2, -20), Vec3(0, 0, -20)};
  m.waypoints.speed = 1.2;  // the 5.7° climb of the first leg needs 1.07 m/s
  Autopilot ap(AttitudeParams{}, SpeedParams{}, GuidanceParams{}, m, VehicleModelParams{});
  ToyVehicle v;
  ASSERT_EQ(ap.Start(v.Sense(0)).status, PlanStatus::kOk);
  int last_leg = 0;
  AutopilotOutput o;
  for (int k = 0; k < 20000 && o.state == MissionState::kRunning; ++k) {
    o = ap.Update(v.Sense(k * 0.01), 0.01);
    EXPECT_GE(o.leg, last_leg);
    last_leg = o.leg;
    for (int i = 0; i < 5; ++i) v.Step(o.thrust_ref, o.deflection_ref, 0.002);
  }
  EXPECT_EQ(o.state, MissionState::kComplete);
  EXPECT_EQ(last_leg, 2);
  EXPECT_LT((v.p - m.waypoints.points.back()).norm(), 1.0 + 0.05);
}

TEST(AutopilotToy, PitchSetPointIsClampedToTheMinSpeedBound) {
  MissionParams m;
  m.type = MissionType::kWaypoints;
  m.waypoints.points = {Vec3(100, 30, 0)};  // 16.7° climb: feasible at 1.4 m/s (needs 1.33)
  m.waypoints.speed = 1.4;
  Autopilot ap(AttitudeParams{}, SpeedParams{}, GuidanceParams{}, m, VehicleModelParams{});
  ToyVehicle v;
  ASSERT_EQ(ap.Start(v.Sense(0)).status, PlanStatus::kOk);
  v.u = 0.5;  // at 0.5 m/s only asin(0.25·0.301) = 4.3° can be held
  const AutopilotOutput o = ap.Update(v.Sense(0), 0.01);
  EXPECT_TRUE(o.pitch_limited);
  EXPECT_NEAR(o.pitch_ref, std::asin(0.6 * 25 * 0.25 * std::tan(0.7 * DegToRad(25.0)) / (80 * 9.81 * 0.02)), 1e-12);
}

}  // namespace
}  // namespace swan

// The Y-up → ENU / FLU maps of the ROS node (apps/swan_ros/ros_frames.hpp, docs/ros.md "Frames").
#include "ros_frames.hpp"
#include "vehicle_bridge.hpp"
#include "vehicle_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"

namespace swan::rosbridge {
namespace {

constexpr double kTol = 1e-12;

/// ROS's (roll, pitch, yaw) of an ENU attitude, yaw–pitch–roll about z, y, x (REP 103), computed
/// here from the rotation matrix so the test does not lean on the code under test.
Vec3 RosRollPitchYaw(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(R(2, 0)), std::atan2(R(1, 0), R(0, 0))};
}

TEST(RosFrames, WorldPointsMapToEastNorthUp) {
  // The paper's docking target (50, 20, −50): 50 m along X0 (east), 20 m up, 50 m along −Z0 (north).
  const Vec3 enu = EnuFromWorld({50.0, 20.0, -50.0});
  EXPECT_EQ(enu, Vec3(50.0, 50.0, 20.0));
  EXPECT_EQ(WorldFromEnu(enu), Vec3(50.0, 20.0, -50.0));
  // The map is the rotation C, a proper one (no mirror): det = +1 and it agrees with EnuFromWorld.
  EXPECT_NEAR(EnuFromSwan().determinant(), 1.0, kTol);
  const Vec3 v(0.3, -1.7, 2.9);
  EXPECT_LT((EnuFromSwan() * v - EnuFromWorld(v)).norm(), kTol);
  EXPECT_LT((EnuFromSwan() * v - FluFromBody(v)).norm(), kTol);
}

TEST(RosFrames, BodyAxesMapToForwardLeftUp) {
  EXPECT_EQ(FluFromBody(Vec3::UnitX()), Vec3::UnitX());   // forward stays forward
  EXPECT_EQ(FluFromBody(Vec3::UnitY()), Vec3::UnitZ());   // y_b up → z up
  EXPECT_EQ(FluFromBody(Vec3::UnitZ()), -Vec3::UnitY());  // z_b starboard → −y (right)
}

TEST(RosFrames, LevelAttitudeIsTheIdentity) {
  const Quat q = EnuAttitude(Quat::Identity());
  EXPECT_NEAR(q.angularDistance(Quat::Identity()), 0.0, kTol);
}

TEST(RosFrames, HeadingNinetyIsYawNinetyFacingNorth) {
  const Quat q = EnuAttitudeFromEuler(DegToRad(90.0), 0.0, 0.0);
  const Quat yaw90(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  EXPECT_NEAR(q.angularDistance(yaw90), 0.0, 1e-12);
  EXPECT_LT((q * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);  // nose north
  EXPECT_NEAR(RosRollPitchYaw(q).z(), kPi / 2, 1e-12);
}

TEST(RosFrames, NoseUpIsNegativeRosPitch) {
  const double psi = DegToRad(20.0);
  const Quat q = EnuAttitudeFromEuler(0.0, psi, 0.0);
  const Vec3 nose = q * Vec3::UnitX();
  EXPECT_NEAR(nose.z(), std::sin(psi), 1e-12);  // the nose points up
  EXPECT_NEAR(RosRollPitchYaw(q).y(), -psi, 1e-12);
}

TEST(RosFrames, StarboardDownIsPositiveRosRoll) {
  const double roll = DegToRad(15.0);
  const Quat q = EnuAttitudeFromEuler(0.0, 0.0, roll);
  EXPECT_LT((q * -Vec3::UnitY()).z(), 0.0);  // the starboard (right) side goes down
  EXPECT_GT((q * Vec3::UnitY()).z(), 0.0);   // the port (left) side comes up
  EXPECT_NEAR(RosRollPitchYaw(q).x(), roll, 1e-12);
}

TEST(RosFrames, RandomAttitudesGiveYawHeadingPitchMinusPsiRollTheta) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> heading(-3.1, 3.1), pitch(-1.5, 1.5), roll(-3.1, 3.1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const double phi = heading(rng), psi = pitch(rng), theta = roll(rng);
    const Mat3 R_0b = RotationFromEuler({phi, psi, theta});
    const Quat q = EnuAttitudeFromEuler(phi, psi, theta);
    // The same rotation as ROS's yaw–pitch–roll (phi, −psi, theta) ...
    const Vec3 rpy = RosRollPitchYaw(q);
    EXPECT_NEAR(rpy.x(), theta, 1e-9);
    EXPECT_NEAR(rpy.y(), -psi, 1e-9);
    EXPECT_NEAR(rpy.z(), phi, 1e-9);
    // ... and consistent with the vector maps: a body vector turned into the world and then to
    // ENU equals the same vector in FLU turned by the ENU attitude.
    const Vec3 v_b(unit(rng), unit(rng), unit(rng));
    EXPECT_LT((q * FluFromBody(v_b) - EnuFromWorld(R_0b * v_b)).norm(), 1e-12);
    // SWAN's nose direction (math.md §1.3) in ENU: (cos φ cos ψ, sin φ cos ψ, sin ψ).
    const Vec3 nose(std::cos(phi) * std::cos(psi), std::sin(phi) * std::cos(psi), std::sin(psi));
    EXPECT_LT((q * Vec3::UnitX() - nose).norm(), 1e-12);
    // The quaternion from the state's q_0b is the same rotation.
    EXPECT_NEAR(EnuAttitude(Quat(R_0b)).angularDistance(q), 0.0, 1e-9);
    // A goal's attitude gives the heading back.
    EXPECT_NEAR(WrapPi(HeadingFromEnuAttitude(q) - phi), 0.0, 1e-9);
  }
}

TEST(RosFrames, AVerticalGoalHasNoHeading) {
  const Quat nose_up(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitY()));
  EXPECT_THROW(HeadingFromEnuAttitude(nose_up), std::invalid_argument);
}

TEST(RosFrames, CommandArraysOfThreeOrFourNumbersDecode) {
  VehicleCommand c;
  const double three[] = {0.1, -0.2, 12.0};
  EXPECT_EQ(DecodeVehicleCommand(three, c), "");
  EXPECT_EQ(c.deflection.delta_d, 0.1);
  EXPECT_EQ(c.deflection.delta_r, -0.2);
  EXPECT_EQ(c.prop_speed, 12.0);
  EXPECT_EQ(c.duct, DuctCommandMode::kBalance);
  const double four[] = {0.0, 0.0, 5.0, 3.5};
  EXPECT_EQ(DecodeVehicleCommand(four, c), "");
  EXPECT_EQ(c.duct, DuctCommandMode::kFixedRate);
  EXPECT_EQ(c.duct_rate, 3.5);
}

TEST(RosFrames, CommandArraysOfAnotherLengthAreRefusedWithTheReason) {
  VehicleCommand c;
  c.prop_speed = 7.0;
  const double two[] = {0.1, 0.2};
  const std::string why = DecodeVehicleCommand(two, c);
  EXPECT_NE(why.find("2 numbers"), std::string::npos) << why;
  EXPECT_EQ(c.prop_speed, 7.0);  // untouched
  EXPECT_NE(DecodeVehicleCommand({}, c), "");
}

const std::string kDockScenario = std::string(SWAN_SOURCE_DIR) + "/scenarios/paper/fig8_dock_free.yaml";

TEST(RosBridge, AGoalOutsideTheRangesOfTheScenarioIsRefusedWithTheKeyAndNothingStarts) {
  // A PoseStamped goal becomes mission.dock.target: it must pass the same ranges as the file's key
  // (issue 18, class 2); before, 1e300 m reached the planner.
  for (double far : {2e5, 1e300, -1e308}) {
    VehicleBridge bridge(kDockScenario, {}, "");
    std::string description;
    const std::string why = bridge.StartDock({far, 0.0, -5.0}, {1.0, 0.0, 0.0, 0.0}, description);
    EXPECT_NE(why.find("mission.dock.target"), std::string::npos) << far << ": " << why;
    EXPECT_TRUE(description.empty());
    EXPECT_FALSE(bridge.started());
  }
  VehicleBridge bridge(kDockScenario, {}, "");
  std::string description;
  EXPECT_EQ(bridge.StartDock({60.0, 40.0, -5.0}, {1.0, 0.0, 0.0, 0.0}, description), "");
  EXPECT_TRUE(bridge.started());
}

TEST(RosBridge, HostileCommandArraysAreRefusedWithAReasonAndTheOutputsStayFinite) {
  VehicleBridge bridge(kDockScenario, {}, "");
  bridge.Start(true);
  const double nan = std::nan(""), inf = HUGE_VAL;
  const std::vector<std::vector<double>> bad = {{nan, 0, 10},   {0, inf, 10}, {0, 0, 1e308},   {0, 0, 10, -inf},
                                                {1e300, 0, 10}, {0, 0},       {0, 0, 10, 1, 2}};
  for (const std::vector<double>& c : bad) EXPECT_NE(bridge.SetCommand(c), "") << c.size();
  EXPECT_EQ(bridge.SetCommand({0.1, 0.0, 10.0}), "");
  for (int k = 0; k < 20; ++k) bridge.Step();
  const PeriodOutput o = bridge.Output();
  for (double v : o.truth_position) EXPECT_TRUE(std::isfinite(v));
  for (double v : o.thrust_force) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace swan::rosbridge

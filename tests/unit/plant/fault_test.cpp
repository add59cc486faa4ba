// Injected drive faults (drives.fault_*): a seized drive stops its joint exactly from the fault
// time on while the others keep moving; a weakened drive moves its joint less; neither changes
// anything before the fault time.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "unit/plant/plant_test_util.hpp"

namespace swan {
namespace {

using test::PlantConfig;

constexpr int kSteps = 300;  // 0.3 s at the default dt = 1 ms
constexpr double kFaultTime = 0.1;

/// Joint angles after every step of a run with equal voltages on the three drives.
std::vector<Vec3> JointHistory(const DriveParams& drives) {
  PlantConfig c;
  c.drives = drives;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  ActuatorCommand cmd;
  cmd.motor_voltage = Vec3(6.0, 6.0, 6.0);
  std::vector<Vec3> theta;
  for (int k = 0; k < kSteps; ++k) {
    EXPECT_EQ(StepPlant(m, cmd, s, w, nullptr), StepStatus::kOk) << k;
    theta.push_back(s.theta);
  }
  return theta;
}

DriveParams Faulty(int motor, DriveFault kind, double scale = 0.5) {
  DriveParams d;
  d.fault_motor = motor;
  d.fault_time = kFaultTime;
  d.fault_kind = kind;
  d.fault_torque_scale = scale;
  return d;
}

TEST(DriveFault, AStuckDriveHoldsItsJointExactlyFromTheFaultTimeWhileTheOthersKeepTurning) {
  const std::vector<Vec3> healthy = JointHistory(DriveParams{});
  const std::vector<Vec3> stuck = JointHistory(Faulty(2, DriveFault::kStuck));
  const int first = static_cast<int>(kFaultTime / 1e-3);  // the step that starts at t = fault_time
  // Before the fault the two runs are the same run.
  for (int k = 0; k < first; ++k) EXPECT_EQ(stuck[k], healthy[k]) << k;
  // From then on joint 2 does not move at all; joints 1 and 3 still do.
  for (int k = first; k < kSteps; ++k) EXPECT_EQ(stuck[k][1], stuck[first - 1][1]) << k;
  EXPECT_GT(std::abs(stuck.back()[0] - stuck[first - 1][0]), 1e-3);
  EXPECT_GT(std::abs(stuck.back()[2] - stuck[first - 1][2]), 1e-3);
  // ... and in the healthy run joint 2 does move over the same interval.
  EXPECT_GT(std::abs(healthy.back()[1] - healthy[first - 1][1]), 1e-3);
}

TEST(DriveFault, ASlowedDriveWithFullTorqueIsBitwiseTheHealthyDrive) {
  const std::vector<Vec3> healthy = JointHistory(DriveParams{});
  const std::vector<Vec3> full = JointHistory(Faulty(1, DriveFault::kSlowed, 1.0));
  for (int k = 0; k < kSteps; ++k) EXPECT_EQ(full[k], healthy[k]) << k;
}

TEST(DriveFault, ASlowedDriveMovesItsJointLessThanTheHealthyOneAfterTheFault) {
  const std::vector<Vec3> healthy = JointHistory(DriveParams{});
  const std::vector<Vec3> slowed = JointHistory(Faulty(3, DriveFault::kSlowed, 0.3));
  const int first = static_cast<int>(kFaultTime / 1e-3);
  for (int k = 0; k < first; ++k) EXPECT_EQ(slowed[k], healthy[k]) << k;
  const double moved_healthy = std::abs(healthy.back()[2] - healthy[first - 1][2]);
  const double moved_slowed = std::abs(slowed.back()[2] - slowed[first - 1][2]);
  EXPECT_GT(moved_slowed, 0.0);
  EXPECT_LT(moved_slowed, 0.8 * moved_healthy) << moved_slowed << " vs " << moved_healthy;
}

}  // namespace
}  // namespace swan

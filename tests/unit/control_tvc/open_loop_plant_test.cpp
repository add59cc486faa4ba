// The open-loop controller (paper Fig. 4 and wobble experiments) closed around the full plant:
// hull, propeller, finned duct, three drives coupled through the wrist. Checks the sign
// convention of the torque balance against the plant's own and the thrust-axis tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "swan/control/open_loop.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

struct PlantRun {
  double max_axis_error{0.0};  ///< max angle between the FK thrust axis and the request [rad]
  double max_abs_roll{0.0};    ///< over the evaluation window [rad]
  double final_roll{0.0};
  double mean_duct_rate{0.0};  ///< σ̇ from the plant, averaged over the window [rad/s]
};

PlantRun RunOpenLoop(const OpenLoopParams& op, const TvcParams& tvc, double seconds, double t_eval) {
  const WristModel wrist = WristModel::Build(WristParams{});
  const PlantModel pm = PlantModel::Build(HullParams{}, PropellerParams{}, DuctParams{}, DriveParams{},
                                          EnvironmentParams{}, PlantNumerics{}, wrist);
  InitialConditions ic;
  ic.prop_speed = op.n0;
  PlantState x = MakeInitialState(pm, ic);
  PlantScratch xw = MakeScratch(pm, x);
  OpenLoopController c(wrist, tvc, op);
  const double dt = pm.numerics().dt;  // servo at the plant rate, vehicle loops every 10 steps
  SensorData s = Measure(pm, x, xw, 0.0);
  c.Start(s);
  ActuatorCommand cmd;
  PlantOutputs out;
  PlantRun r;
  int window = 0;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k < steps; ++k) {
    if (k % 10 == 0) c.TickVehicle(s);
    c.TickServo(s, cmd);
    EXPECT_EQ(StepPlant(pm, cmd, x, xw, &out), StepStatus::kOk);
    s = Measure(pm, x, xw, (k + 1) * dt);
    if (s.t >= t_eval) {
      // Request in the roll-free frame vs the FK axis rotated by the measured roll.
      const Deflection want = ScheduledDeflection(op, s.t - dt);
      const Vec3 tb_want = ThrustAxisBody(want);
      const Vec3 tb_have = out.t_b;
      const Vec3 tb_level = Eigen::AngleAxisd(s.roll, Vec3::UnitX()) * tb_have;
      r.max_axis_error = std::max(r.max_axis_error, std::atan2(tb_want.cross(tb_level).norm(), tb_want.dot(tb_level)));
      r.max_abs_roll = std::max(r.max_abs_roll, std::abs(s.roll));
      r.mean_duct_rate += out.duct_rate;
      ++window;
    }
  }
  r.final_roll = s.roll;
  r.mean_duct_rate /= std::max(window, 1);
  return r;
}

OpenLoopParams Fig4() {
  OpenLoopParams op;
  op.n0 = op.n1 = 10.0;
  op.deflection_mode = DeflectionScheduleMode::kSine;
  op.sine_amplitude = DegToRad(10.0);
  op.sine_frequency = 0.5;
  op.sine_start = 1.0;  // let the duct spin up first
  return op;
}

TEST(OpenLoopWithPlant, ThrustAxisFollowsTheSineWithinHalfADegreeWhileTheDuctSpins) {
  const PlantRun r = RunOpenLoop(Fig4(), TvcParams{}, 6.0, 3.0);
  std::printf(
      "Fig. 4 run (n = 10 rev/s, 10 deg 0.5 Hz): max thrust-axis error %.4f deg, "
      "max |roll| %.4f deg, mean duct rate %.3f rad/s\n",
      RadToDeg(r.max_axis_error), RadToDeg(r.max_abs_roll), r.mean_duct_rate);
  EXPECT_LT(r.max_axis_error, DegToRad(0.5));
  // The plant's duct turns at the feed-forward rate −k_σ n (sign conventions agree).
  EXPECT_NEAR(r.mean_duct_rate, -CalcDuctSpeedRatio(ControllerModelParams{}) * 10.0, 0.1);
}

TEST(OpenLoopWithPlant, TorqueBalanceRemovesTheWobbleThatAHeldDuctLeaves) {
  OpenLoopParams op;
  op.n0 = op.n1 = 15.0;
  TvcParams off;
  off.duct.mode = TorqueBalanceMode::kOff;
  const PlantRun held = RunOpenLoop(op, off, 15.0, 10.0);
  const PlantRun bal = RunOpenLoop(op, TvcParams{}, 15.0, 10.0);
  // Held duct: steady roll where W Y_c sin ϑ balances the propeller torque (plant's truth).
  const double q_t = 1025.0 * std::pow(0.2, 5) * 0.015 * 15.0 * 15.0;
  // (printed for the report; the held-duct roll still oscillates about the static value, the
  // plant's roll damping is light)
  std::printf(
      "wobble at n = 15 rev/s: duct held: roll %.3f deg (static estimate %.3f deg); "
      "torque balance + roll loop: max |roll| %.4f deg\n",
      RadToDeg(held.final_roll), RadToDeg(-std::asin(q_t / (80.0 * 9.81 * 0.02))), RadToDeg(bal.max_abs_roll));
  EXPECT_GT(std::abs(held.final_roll), DegToRad(2.0));
  EXPECT_LT(bal.max_abs_roll, 0.05 * std::abs(held.final_roll));
}

}  // namespace
}  // namespace swan

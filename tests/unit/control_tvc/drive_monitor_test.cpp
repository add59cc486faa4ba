// DriveMonitor's weak-drive test and its learned friction (math.md §5.1.1, §5.1.3) on synthetic
// drives whose shaft equation is written here in closed form: a joint that turns one way at a
// slowly varying rate, with a dry friction M, and a motor that gives s K_m i of its torque.
// The voltage each tick is the one the armature equation needs, so only the shaft side differs.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/control/drive_monitor.hpp"

namespace swan {
namespace {

struct SyntheticDrive {
  double friction{0.01};     // the real dry friction M at the motor shaft [N·m]
  double torque_scale{1.0};  // s, from fault_time on
  double fault_time{1e9};    // [s]
};

struct Outcome {
  DriveDiagnosis diagnosis;
  Vec3 learned;
};

/// Runs the monitor for `duration` seconds at 1 kHz on three identical drives, drive 1 (index 0)
/// given by `d`, the others healthy with the estimated friction.
Outcome RunDrives(const SyntheticDrive& d, double duration, const DriveMonitorParams& p = {}) {
  const ControllerModelParams m{};
  const ServoParams servo{};
  DriveMonitor mon(p, m, servo);
  const double dt = 1e-3;
  const double kPi = 3.14159265358979323846;
  Vec3 last_i = Vec3::Zero(), last_rate = Vec3::Zero();
  for (int n = 0; n * dt < duration; ++n) {
    const double t = n * dt;
    // Joint rate 1 ± 0.5 rad/s, one way: the viscous part b i_g θ̇ varies 0.005-0.015 N·m.
    const double rate = 1.0 + 0.5 * std::sin(2.0 * kPi * 0.2 * t);
    const double accel = 0.5 * 2.0 * kPi * 0.2 * std::cos(2.0 * kPi * 0.2 * t);
    const double w_m = m.gear_ratio * rate;
    SensorData s{};
    s.t = t;
    for (int k = 0; k < 3; ++k) {
      const double friction = k == 0 ? d.friction : servo.friction_torque;
      const double scale = (k == 0 && t >= d.fault_time) ? d.torque_scale : 1.0;
      const double load = p.rotor_inertia * m.gear_ratio * accel + m.viscous_friction * w_m + friction;
      s.theta_rate[k] = rate;
      s.motor_current[k] = load / (scale * m.torque_constant);
    }
    Vec3 u = Vec3::Zero();
    if (n > 0) {
      for (int k = 0; k < 3; ++k) {
        u[k] = m.motor_resistance * 0.5 * (s.motor_current[k] + last_i[k]) +
               m.back_emf_constant * m.gear_ratio * 0.5 * (s.theta_rate[k] + last_rate[k]) +
               p.motor_inductance * (s.motor_current[k] - last_i[k]) / dt;
      }
    }
    mon.Update(s, u, dt);
    last_i = s.motor_current;
    last_rate = s.theta_rate;
  }
  return {mon.diagnosis(), mon.learned_friction()};
}

TEST(DriveMonitorFriction, AHealthyDriveWithMoreFrictionThanEstimatedIsLearnedNotFlagged) {
  for (const double ratio : {0.5, 1.5, 2.0, 2.5}) {
    const Outcome o = RunDrives({.friction = 0.01 * ratio}, 60.0);
    EXPECT_EQ(o.diagnosis.kind, DriveFaultClass::kNone) << ratio << " x the estimate";
    // The learned friction is the real one (the synthetic drive has no load the model ignores).
    EXPECT_NEAR(o.learned[0], 0.01 * ratio, 0.01 * 0.02) << ratio;
    EXPECT_NEAR(o.learned[1], 0.01, 0.01 * 0.02);
  }
}

TEST(DriveMonitorFriction, WithoutLearningTheSameDriveReadsAsWeak) {
  // The case the learning is for: with the fixed estimate, twice the friction looks like a
  // motor that gives (b w + M_hat) / (b w + 2 M_hat) = 0.5-0.75 of its torque.
  DriveMonitorParams fixed;
  fixed.friction_learn_time = 0.0;
  const Outcome o = RunDrives({.friction = 0.02}, 60.0, fixed);
  EXPECT_EQ(o.diagnosis.kind, DriveFaultClass::kWeak);
  EXPECT_EQ(o.diagnosis.drive, 0);
  EXPECT_DOUBLE_EQ(o.learned[0], 0.01) << "nothing is learned with friction_learn_time = 0";
}

TEST(DriveMonitorFriction, AWeakDriveIsFoundAfterItsFrictionWasLearned) {
  // A drive with 2.5 times the estimated friction, learned for 20 s, then losing half its torque:
  // found within 0.5 s, with an estimate of the torque left near 0.5, and not learned away.
  for (const double scale : {0.3, 0.5}) {
    const Outcome o = RunDrives({.friction = 0.025, .torque_scale = scale, .fault_time = 20.0}, 25.0);
    EXPECT_EQ(o.diagnosis.kind, DriveFaultClass::kWeak) << scale;
    EXPECT_EQ(o.diagnosis.drive, 0);
    EXPECT_GE(o.diagnosis.time, 20.0);
    EXPECT_LE(o.diagnosis.time, 20.5) << scale;
    EXPECT_NEAR(o.diagnosis.torque_ratio, scale, 0.05) << scale;
    EXPECT_NEAR(o.learned[0], 0.025, 0.025 * 0.05) << "the fault must not be taken for friction";
  }
}

TEST(DriveMonitorFriction, TheLearnedFrictionStaysWithinItsBounds) {
  // Ten times the estimate: the learning stops at friction_max_ratio (3) times the estimate and the
  // drive, needing more than any friction the monitor accepts, reads as weak.
  const Outcome o = RunDrives({.friction = 0.1}, 30.0);
  EXPECT_NEAR(o.learned[0], 0.03, 1e-12);
  EXPECT_EQ(o.diagnosis.kind, DriveFaultClass::kWeak);
  // And never below zero: a drive with no friction at all.
  const Outcome none = RunDrives({.friction = 0.0}, 30.0);
  EXPECT_GE(none.learned[0], 0.0);
  EXPECT_NEAR(none.learned[0], 0.0, 0.01 * 0.02);
  EXPECT_EQ(none.diagnosis.kind, DriveFaultClass::kNone);
}

}  // namespace
}  // namespace swan

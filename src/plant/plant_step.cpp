// StepPlant as a sequence of named steps (the steps live with their models: drive.cpp, hull.cpp,
// current.cpp, propeller.cpp, wrist_loads.cpp), the wrist pose it carries, the initial state and
// scratch, and Measure. No allocation, no exceptions in the step (fixed-size Eigen only).
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plant_internal.hpp"
#include "swan/common/angles.hpp"
#include "swan/plant/plant.hpp"
#include "swan/wrist/thrust.hpp"

namespace swan {
namespace {

using plant_internal::WristPoseAt;

// Keeps a converged FK in the scratch: the warm start of the next FK, and the Jacobian inverse the
// next step couples the drives with ("singular" when |det J| ≤ 1e-9).
void KeepWristPose(const FkResult& fk, PlantScratch& w) {
  w.R_sp = fk.R_sp;
  w.q_sp = fk.q_sp;
  const double det = fk.jacobian_det;
  w.wrist_singular = !(std::isfinite(det) && std::abs(det) > 1e-9);
  w.J_inv = w.wrist_singular ? Mat3::Zero() : fk.jacobian_inverse;
}

/// Joint rates θ̇_i = ω_m,i / i_g of the three drives [rad/s].
inline Vec3 JointRates(const PlantState& s, double gear) {
  return Vec3(s.motor[0].speed, s.motor[1].speed, s.motor[2].speed) / gear;
}

/// Body vector from a wrist-frame vector: (v_bx, v_by, v_bz) = (v_sz, v_sx, v_sy). math.md §1.4.
inline Vec3 BodyFromWrist(const Vec3& v_s) { return {v_s.z(), v_s.x(), v_s.y()}; }

// Brings cos θ_i, sin θ_i to the current θ: by angle addition over the increment since they were
// last valid (θ_new − θ_old is exact when the increment is small), or directly when the increment
// is large, they were never set, or they have been carried kCarryRefresh − 1 times (the joint
// trigonometry refreshes on the kCarryRefresh-th call, counting the direct one). Either way they
// agree with std::cos/std::sin of θ to 1e-14 (tested).
void UpdateJointTrig(const Vec3& theta, JointTrig& j) {
  const Vec3 d = theta - j.theta;
  const bool carried = d.cwiseAbs().maxCoeff() <= kSmallAngle && j.CanCarry(kCarryRefresh - 1);
  if (carried) {
    for (int k = 0; k < 3; ++k) AddSmallAngle(d[k], j.cos_theta[k], j.sin_theta[k]);
  } else {
    for (int k = 0; k < 3; ++k) {
      j.cos_theta[k] = std::cos(theta[k]);
      j.sin_theta[k] = std::sin(theta[k]);
    }
  }
  j.Close(carried, true);
  j.theta = theta;
}

// FK at the new joint angles, warm-started from the last pose; skipped when no joint moved (all
// drives stuck), because the last pose is then exact. The warm start is predicted to first order,
// R ≈ exp([J⁻¹ Δθ]×) R_start, which leaves Newton a residual of O(|Δθ|²) instead of O(|Δθ|). The
// O(|Δθ|²) part of that residual changes little from one step to the next, so the rotation Newton
// had to add last step (fk_correction) is added to the guess as well: Newton then starts from
// O(|Δθ|³) and mostly needs a single iteration.
FkStatus UpdateWristPose(const PlantModel& m, const Vec3& theta_start, const Vec3& theta, PlantScratch& w) {
  if (theta == theta_start) {
    w.fk_correction.setZero();
    return FkStatus::kOk;
  }
  const Vec3 rot = w.J_inv * (theta - theta_start) + w.fk_correction;
  const Quat dq(1.0, 0.5 * rot.x(), 0.5 * rot.y(), 0.5 * rot.z());
  UpdateJointTrig(theta, w.joint_trig);
  const FkResult fk =
      SolveFkPose(m.wrist(), theta, w.joint_trig.cos_theta, w.joint_trig.sin_theta, Quat((dq * w.q_sp).normalized()));
  if (fk.status == FkStatus::kNotConverged) {
    w.fk_correction.setZero();
    return fk.status;
  }
  KeepWristPose(fk, w);
  // A recovered FK did not start from the guess: its steps say nothing about the next one.
  if (fk.status == FkStatus::kOk)
    w.fk_correction += fk.correction;
  else
    w.fk_correction.setZero();
  return fk.status;
}

struct DriveTotals {
  double duct_torque_sum{0.0};  ///< Q_d summed over the sub-steps [N·m]
  WristLoads loads;             ///< of the last sub-step
  Vec3 voltage{Vec3::Zero()};   ///< applied in the last sub-step [V]
  Vec3 friction{Vec3::Zero()};  ///< of the last sub-step [N·m]
};

// The drives over the step's motor sub-steps, coupled through the wrist loads at the step-start
// pose. The loads are held over a sub-step at the joint rates predicted for its middle,
// θ̇ + ½ h θ̈ with the last sub-step's θ̈ (0 for a stuck drive): the midpoint rule, second order in
// h, where the rates at the sub-step start gave first.
DriveTotals StepDrives(const PlantModel& m, const ActuatorCommand& cmd, const Mat3& R_sp, const Mat3& J_inv,
                       PlantState& s, Vec3& theta_accel) {
  const DriveParams& dp = m.drives();
  const int fault = plant_internal::ActiveDriveFault(dp, s.t);
  const Vec3 u = plant_internal::DriveVoltages(dp, cmd, fault);
  const double h = m.motor_step(), gear = dp.gear_ratio;
  DriveTotals r;
  r.voltage = u;
  for (int j = 0; j < m.numerics().motor_substeps; ++j) {
    const Vec3 theta_rate_mid = JointRates(s, gear) + 0.5 * h * theta_accel;
    r.loads = CalcWristLoads(m, R_sp, J_inv, theta_rate_mid, theta_accel);
    r.duct_torque_sum += r.loads.duct_torque;
    for (int k = 0; k < 3; ++k) {
      MotorState& ms = s.motor[static_cast<std::size_t>(k)];
      const double w_old = ms.speed;
      const plant_internal::DriveSubStep d =
          plant_internal::StepPlantDrive(m, u[k], r.loads.shaft_torque[k], k == fault, ms);
      r.voltage[k] = d.voltage;
      r.friction[k] = d.friction;
      s.theta[k] += d.shaft_angle / gear;
      theta_accel[k] = ms.stuck ? 0.0 : (ms.speed - w_old) / (gear * h);
    }
  }
  return r;
}

// Hull wrench in {b}: thrust at P, propeller reaction torque, wrist (duct + platform) reaction.
Vec6 HullWrench(const PlantModel& m, const PropellerForces& prop, const Vec3& t_b, const Vec3& reaction_s) {
  const Vec3 F_thrust = prop.thrust * t_b;
  Vec6 tau;
  tau.head<3>() = F_thrust;
  tau.tail<3>() = MomentAboutG(F_thrust, m.hull().thrust_arm) - m.propeller().spin_direction * prop.torque * t_b -
                  BodyFromWrist(reaction_s);
  return tau;
}

// A non-finite or exploding state.
bool Diverged(const PlantState& s) {
  const bool finite = s.p_0G.allFinite() && s.v_b.allFinite() && s.w_b.allFinite() && s.q_0b.coeffs().allFinite() &&
                      s.theta.allFinite() && std::isfinite(s.prop_speed) &&
                      std::isfinite(s.motor[0].current + s.motor[1].current + s.motor[2].current + s.motor[0].speed +
                                    s.motor[1].speed + s.motor[2].speed);
  return !finite || s.v_b.norm() > 1e3 || s.w_b.norm() > 1e4 ||
         std::abs(s.motor[0].speed) + std::abs(s.motor[1].speed) + std::abs(s.motor[2].speed) > 1e7;
}

}  // namespace

PlantState MakeInitialState(const PlantModel& m, const InitialConditions& ic) {
  PlantState s;
  s.p_0G = ic.p_0G;
  s.q_0b = Quat(RotationFromEuler({ic.heading, ic.pitch, ic.roll})).normalized();
  s.v_b = Vec3(ic.speed, 0.0, 0.0);
  s.theta = m.wrist().theta_home() + ic.motor_q;
  s.prop_speed = ic.prop_speed;
  for (MotorState& ms : s.motor) ms.stuck = m.drives().coulomb_friction > 0.0;
  return s;
}

PlantScratch MakeScratch(const PlantModel& m, const PlantState& s) {
  PlantScratch w;
  const FkResult fk = SolveFk(m.wrist(), s.theta, nullptr);
  if (fk.status == FkStatus::kNotConverged) {
    throw std::invalid_argument("MakeScratch: wrist FK failed for the joint angles of the state");
  }
  KeepWristPose(fk, w);
  w.random = plant_internal::SeedGaussianStream(m.environment().seed);
  (void)EulerFromRotation(s.q_0b.toRotationMatrix(), w.attitude);
  return w;
}

StepStatus StepPlant(const PlantModel& m, const ActuatorCommand& cmd, PlantState& s, PlantScratch& w,
                     PlantOutputs* out) {
  if (!cmd.motor_voltage.allFinite() || !std::isfinite(cmd.prop_speed)) return StepStatus::kNonFinite;
  const double gear = m.drives().gear_ratio;
  StepStatus status = w.wrist_singular ? StepStatus::kWristSingular : StepStatus::kOk;

  // The wrist pose at the step start is held over the step.
  const Vec3 theta_start = s.theta;
  const WristPoseAt start{w.J_inv, w.R_sp.col(2), JointRates(s, gear)};
  const Mat3 R_sp = w.R_sp;
  const Vec3 t_b = BodyFromWrist(start.t_s);

  const double n_start = s.prop_speed;
  plant_internal::StepPropellerSpeed(m, cmd.prop_speed, s.prop_speed);
  const Vec3 current_0 = plant_internal::WaterCurrent(m, s);  // at the step-start height of G
  const double axial = (s.v_b - s.q_0b.conjugate() * current_0).dot(t_b);
  const PropellerForces prop = plant_internal::MeanPropellerForces(m, n_start, s.prop_speed, axial);

  const DriveTotals drives = StepDrives(m, cmd, R_sp, start.J_inv, s, w.theta_accel);
  const FkStatus fk_status = UpdateWristPose(m, theta_start, s.theta, w);
  if (fk_status == FkStatus::kNotConverged && status == StepStatus::kOk) status = StepStatus::kFkFailed;

  const double inv_sub = 1.0 / m.numerics().motor_substeps;
  const bool end_pose = !w.wrist_singular && fk_status != FkStatus::kNotConverged;
  const WristPoseAt end{end_pose ? w.J_inv : start.J_inv, end_pose ? Vec3(w.R_sp.col(2)) : start.t_s,
                        JointRates(s, gear)};
  const double duct_torque_mean = drives.duct_torque_sum * inv_sub;
  const Vec6 tau = HullWrench(m, prop, t_b, plant_internal::MeanWristReaction(m, start, end, duct_torque_mean));
  plant_internal::StepHull(m, tau, current_0, s);
  plant_internal::StepCurrentVariation(m, s.current_variation, w.random);
  s.t += m.numerics().dt;
  (void)EulerFromRotation(s.q_0b.toRotationMatrix(), w.attitude);

  if (out) {
    out->thrust = prop.thrust;
    out->prop_torque = prop.torque;
    out->duct_torque = duct_torque_mean;
    out->duct_rate = start.t_s.dot(start.J_inv * end.theta_rate);
    out->t_b = t_b;
    out->current_0 = current_0;
    out->motor_voltage = drives.voltage;
    out->motor_load = drives.loads.shaft_torque;
    out->motor_friction = drives.friction;
    for (std::size_t k = 0; k < 3; ++k) out->motor_stuck[k] = s.motor[k].stuck;
    out->joint_torque = drives.loads.joint_torque;
    out->fk_status = fk_status;
    out->force_b = tau.head<3>();
    out->moment_b = tau.tail<3>();
  }
  return Diverged(s) ? StepStatus::kNonFinite : status;
}

Deflection ThrustDeflection(const PlantScratch& w) { return FkDeflection(w.R_sp); }

double DuctAngle(const PlantModel& m, const PlantState& s, const PlantScratch& w) {
  return FkDuctAngle(m.wrist(), s.theta, w.R_sp);
}

SensorData Measure(const PlantModel& m, const PlantState& s, const PlantScratch& w, double t) {
  SensorData d;
  d.t = t;
  d.theta = s.theta;
  const double gear = m.drives().gear_ratio;
  for (std::size_t k = 0; k < 3; ++k) {
    d.theta_rate[static_cast<Eigen::Index>(k)] = s.motor[k].speed / gear;
    d.motor_current[static_cast<Eigen::Index>(k)] = s.motor[k].current;
  }
  d.prop_speed = s.prop_speed;
  d.p_0G = s.p_0G;
  d.v_b = s.v_b;
  d.heading = w.attitude.e.heading;
  d.pitch = w.attitude.e.pitch;
  d.roll = w.attitude.e.roll;
  d.w_b = s.w_b;
  return d;
}

}  // namespace swan

#include "swan/control/vehicle_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "swan/common/angles.hpp"
#include "swan/control/min_speed.hpp"

namespace swan {

VehicleController::VehicleController(const WristModel& wrist, const TvcParams& tvc, const AttitudeParams& attitude,
                                     const SpeedParams& speed, const GuidanceParams& guidance,
                                     const MissionParams& mission, const VehicleModelParams& vehicle,
                                     const DriveMonitorParams& fault_detection)
    : autopilot_(attitude, speed, guidance, mission, vehicle),
      tvc_(wrist, tvc),
      monitor_(fault_detection, tvc.model, tvc.servo),
      min_speed_(fault_detection.degraded_min_speed),
      ramp_(fault_detection.degraded_thrust_ramp) {
  // Roll bound of the degraded mode (math.md §5.1.2): the static roll of the unbalanced propeller
  // torque, m g Y_c sin ϑ_s = ρ D⁵ K_Q n², kept at half the bound.
  const double q_max = RestoringMomentScale(vehicle) * std::sin(0.5 * fault_detection.roll_max);
  const double d = tvc.model.prop_diameter;
  n_degraded_ = std::sqrt(q_max / (tvc.model.water_density * d * d * d * d * d * tvc.model.k_q));
  const double thrust =
      vehicle.water_density * std::pow(vehicle.prop_diameter, 4) * vehicle.prop_kt * n_degraded_ * n_degraded_;
  u_degraded_ = MaxSpeedAtThrust(vehicle, thrust, 0.0);
}

void VehicleController::Start(const SensorData& s) {
  autopilot_.Start(s);
  tvc_.Start(s);
  tvc_.ReleaseDuctRate();
  monitor_.Reset();
  reach_ = HeldReachableSet{};
  unreachable_since_ = -1.0;
  unreachable_[0] = '\0';
  degraded_failure_[0] = '\0';
  q_degraded_ = 0.0;
  reversal_ = false;
  last_voltage_.setZero();
  t_vehicle_ = t_servo_ = s.t;
  telemetry_ = ControlTelemetry{};
  tvc_.FillTelemetry(telemetry_);
}

void VehicleController::TickVehicle(const SensorData& s) {
  const double dt = s.t - t_vehicle_;
  t_vehicle_ = s.t;
  last_ = autopilot_.Update(s, dt);
  if (tvc_.held_drive() >= 0 && degraded_failure_[0] == '\0' && autopilot_.mission_state() == MissionState::kFailed) {
    // The mission failed on two drives: say so, with the fault and the limits the mode flew under.
    const DriveDiagnosis& d = monitor_.diagnosis();
    std::snprintf(degraded_failure_, sizeof degraded_failure_,
                  "drive %d %s at t = %.6g s, flying on two drives with the propeller limited to %.3g rev/s by the "
                  "roll bound (top speed %.3g m/s): %s",
                  d.drive + 1, d.kind == DriveFaultClass::kStuck ? "stuck" : "ran away", d.time, n_degraded_,
                  u_degraded_, autopilot_.failure_reason());
  }
  // Degraded mode: the propeller speed limited by the roll bound (math.md §5.1.2).
  double n_ref = last_.prop_speed_ref;
  if (tvc_.held_drive() >= 0) n_ref = DegradedPropSpeed(n_ref, s.t, dt);
  tvc_.SetDemand(last_.deflection_ref, n_ref);
  tvc_.UpdateVehicle(s, dt);
  telemetry_.heading_ref = last_.heading_ref;
  telemetry_.pitch_ref = last_.pitch_ref;
  telemetry_.speed_ref = last_.speed_ref;
  telemetry_.thrust_ref = last_.thrust_ref;
  telemetry_.cross_track = last_.cross_track;
  telemetry_.leg = last_.leg;
  telemetry_.holding = last_.phase == AutopilotPhase::kHolding;
  const DockingSupervisor& dock = autopilot_.dock_supervisor();
  const PresetHoldPrediction& pred = dock.prediction();
  telemetry_.dock_hold_prediction = pred.evaluated ? (pred.feasible ? 1 : 0) : -1;
  telemetry_.dock_cross_current = pred.across;
  telemetry_.dock_cross_limit = pred.limit;
  telemetry_.dock_heading_released = dock.heading_released();
  tvc_.FillTelemetry(telemetry_);
}

double VehicleController::DegradedPropSpeed(double n_ref, double t, double dt) {
  // The speed limit of the roll bound, rising from 0 over degraded_thrust_ramp after the hold.
  // A reversal of the propeller reverses its unbalanced roll torque q = n|n|: as a step, twice
  // the static roll's torque, which a lightly damped roll mode answers with up to three times the
  // static roll. So a reversal moves q through zero at most at q_max per degraded_thrust_ramp, a
  // change slower than the roll period (math.md §5.1.2); any other change is followed at once.
  const double n_max = ramp_ > 0.0 ? n_degraded_ * std::clamp((t - t_hold_) / ramp_, 0.0, 1.0) : n_degraded_;
  const double q_target = std::clamp(n_ref, -n_max, n_max) * std::min(std::abs(n_ref), n_max);
  const bool reversing = q_target * q_degraded_ < 0.0 ||
                         (reversal_ && q_target * reversal_sign_ > 0.0 && std::abs(q_degraded_) < std::abs(q_target));
  if (ramp_ > 0.0 && reversing) {
    if (!reversal_) reversal_sign_ = q_target > 0.0 ? 1.0 : -1.0;
    reversal_ = true;
    const double step = n_degraded_ * n_degraded_ / ramp_ * std::max(dt, 0.0);
    q_degraded_ += std::clamp(q_target - q_degraded_, -step, step);
  } else {
    reversal_ = false;
    q_degraded_ = q_target;
  }
  return std::copysign(std::sqrt(std::abs(q_degraded_)), q_degraded_);
}

void VehicleController::TickServo(const SensorData& s, ActuatorCommand& out) {
  const double dt = s.t - t_servo_;
  t_servo_ = s.t;
  if (!monitor_.faulted() && monitor_.Update(s, last_voltage_, dt).kind != DriveFaultClass::kNone) {
    const DriveDiagnosis& d = monitor_.diagnosis();
    telemetry_.fault_drive = d.drive + 1;
    telemetry_.fault_class = static_cast<int>(d.kind);
    telemetry_.fault_time = d.time;
    if (monitor_.faulted()) {
      // A drive stuck or ran away: hold it (its power cut) and point the thrust with the two
      // others. A weak drive stays in use (docs/faults.md).
      tvc_.HoldDrive(d.drive);
      t_hold_ = s.t;
      q_degraded_ = 0.0;
      reversal_ = false;
      reach_ = ComputeHeldReachableSet(tvc_.wrist(), d.drive, s.theta(d.drive), s.roll, tvc_.wrist().tilt_reach_max());
      if (u_degraded_ < min_speed_ && unreachable_[0] == '\0') {
        std::snprintf(unreachable_, sizeof unreachable_,
                      "drive %d %s at t = %.6g s; the roll bound limits the thrust to a top speed of %.3g m/s, "
                      "below degraded_min_speed = %.3g m/s",
                      d.drive + 1, d.kind == DriveFaultClass::kStuck ? "stuck" : "ran away", d.time, u_degraded_,
                      min_speed_);
      }
    }
  }
  tvc_.TickServo(s, dt, out);
  if (tvc_.held_drive() >= 0 && unreachable_[0] == '\0') {
    // The demanded axis has had no duct angle for the held joint for 0.5 s: not reachable.
    if (tvc_.held_solved()) {
      unreachable_since_ = -1.0;
    } else if (unreachable_since_ < 0.0) {
      unreachable_since_ = s.t;
    } else if (s.t - unreachable_since_ >= 0.5) {
      std::snprintf(unreachable_, sizeof unreachable_,
                    "drive %d held: the demanded thrust axis has had no duct angle that spares it since t = %.6g s "
                    "(reachable tilt %.3g-%.3g deg over azimuths)",
                    tvc_.held_drive() + 1, unreachable_since_, RadToDeg(reach_.tilt_min_over_azimuths),
                    RadToDeg(reach_.tilt_max_over_azimuths));
    }
  }
  last_voltage_ = out.motor_voltage;
  tvc_.FillTelemetry(telemetry_);
}

}  // namespace swan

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
  last_voltage_.setZero();
  t_vehicle_ = t_servo_ = s.t;
  telemetry_ = ControlTelemetry{};
  tvc_.FillTelemetry(telemetry_);
}

void VehicleController::TickVehicle(const SensorData& s) {
  const double dt = s.t - t_vehicle_;
  t_vehicle_ = s.t;
  last_ = autopilot_.Update(s, dt);
  // Degraded mode: the propeller speed limited by the roll bound (math.md §5.1.2).
  double n_ref = last_.prop_speed_ref;
  if (tvc_.held_drive() >= 0) {
    const double n_max = ramp_ > 0.0 ? n_degraded_ * std::clamp((s.t - t_hold_) / ramp_, 0.0, 1.0) : n_degraded_;
    n_ref = std::clamp(n_ref, -n_max, n_max);
  }
  tvc_.SetDemand(last_.deflection_ref, n_ref);
  tvc_.UpdateVehicle(s, dt);
  telemetry_.heading_ref = last_.heading_ref;
  telemetry_.pitch_ref = last_.pitch_ref;
  telemetry_.speed_ref = last_.speed_ref;
  telemetry_.thrust_ref = last_.thrust_ref;
  telemetry_.cross_track = last_.cross_track;
  telemetry_.leg = last_.leg;
  telemetry_.holding = last_.phase == AutopilotPhase::kHolding;
  tvc_.FillTelemetry(telemetry_);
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

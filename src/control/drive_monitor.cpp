#include "swan/control/drive_monitor.hpp"

#include <cmath>

namespace swan {

DriveMonitor::DriveMonitor(const DriveMonitorParams& p, const ControllerModelParams& model, const ServoParams& servo)
    : p_(p), m_(model), stuck_current_(p.stuck_torque_ratio * servo.friction_torque / model.torque_constant) {}

void DriveMonitor::Reset() {
  d_ = DriveDiagnosis{};
  stuck_for_.setZero();
  runaway_for_.setZero();
  have_last_ = false;
}

const DriveDiagnosis& DriveMonitor::Update(const SensorData& s, const Vec3& u_prev, double dt) {
  if (!p_.enabled || faulted() || !(dt > 0.0)) return d_;
  const bool integrate = have_last_;
  for (int k = 0; k < 3; ++k) {
    const double rate = s.theta_rate[k];
    const double i = s.motor_current[k];
    const double i_mean = integrate ? 0.5 * (i + last_current_[k]) : i;
    const double rate_mean = integrate ? 0.5 * (rate + last_rate_[k]) : rate;
    const double di = integrate ? i - last_current_[k] : 0.0;
    const double r_u = u_prev[k] - m_.motor_resistance * i_mean - m_.back_emf_constant * m_.gear_ratio * rate_mean -
                       p_.motor_inductance * di / dt;
    d_.voltage_residual[k] = r_u;
    runaway_for_[k] = std::abs(r_u) > p_.voltage_residual ? runaway_for_[k] + dt : 0.0;
    stuck_for_[k] = (std::abs(rate) < p_.stuck_rate && std::abs(i) > stuck_current_) ? stuck_for_[k] + dt : 0.0;
    // The runaway test first: a runaway drive blocked by the mechanism also looks stuck.
    const DriveFaultClass kind = runaway_for_[k] >= p_.persistence ? DriveFaultClass::kRunaway
                                 : stuck_for_[k] >= p_.persistence ? DriveFaultClass::kStuck
                                                                   : DriveFaultClass::kNone;
    if (kind != DriveFaultClass::kNone) {
      d_.kind = kind;
      d_.drive = k;
      d_.time = s.t;
      break;
    }
  }
  last_current_ = s.motor_current;
  last_rate_ = s.theta_rate;
  have_last_ = true;
  return d_;
}

}  // namespace swan

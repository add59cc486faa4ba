#include "swan/control/drive_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace swan {
namespace {

/// x / threshold for a peak, kept finite (a zero or denormal threshold gives the cap).
inline double Ratio(double x, double threshold) {
  constexpr double kCap = 1e6;
  return x < kCap * threshold ? x / threshold : kCap;
}

}  // namespace

DriveMonitor::DriveMonitor(const DriveMonitorParams& p, const ControllerModelParams& model, const ServoParams& servo)
    : p_(p),
      m_(model),
      stuck_current_(p.stuck_torque_ratio * servo.friction_torque / model.torque_constant),
      weak_current_(p.weak_min_torque * servo.friction_torque / model.torque_constant),
      friction_(servo.friction_torque) {}

void DriveMonitor::Reset() {
  d_ = DriveDiagnosis{};
  peaks_ = DriveMonitorPeaks{};
  stuck_for_.setZero();
  runaway_for_.setZero();
  weak_for_.setZero();
  i_f_.setZero();
  w_f_.setZero();
  fr_f_.setZero();
  slip_for_.setZero();
  friction_offset_.setZero();
  learn_for_.setZero();
  weak_pause_.setZero();
  have_last_ = false;
}

void DriveMonitor::LearnFriction(int k, double extra_friction, double dt) {
  if (!learning()) return;
  // The plain mean over the first friction_learn_start of the test's time, then a forgetting of memory T_L.
  learn_for_[k] += dt;
  const double memory = learn_for_[k] < p_.friction_learn_start ? learn_for_[k] : p_.friction_learn_time;
  const double updated = friction_offset_[k] + std::min(dt / memory, 1.0) * (extra_friction - friction_offset_[k]);
  friction_offset_[k] = std::clamp(updated, -friction_, (p_.friction_max_ratio - 1.0) * friction_);
}

const DriveDiagnosis& DriveMonitor::Update(const SensorData& s, const Vec3& u_prev, double dt) {
  if (!p_.enabled || faulted() || !(dt > 0.0)) return d_;
  const bool integrate = have_last_;
  // One low-pass coefficient for both sides of the shaft equation (math.md §5.1.1).
  const double a = dt / (p_.weak_filter_time + dt);
  const double inv_accel = 1.0 / (p_.weak_filter_time + dt);
  const bool watch_weak = d_.kind == DriveFaultClass::kNone;
  for (int k = 0; k < 3; ++k) {
    const double rate = s.theta_rate[k];
    const double i = s.motor_current[k];
    const double i_mean = integrate ? 0.5 * (i + last_current_[k]) : i;
    const double rate_mean = integrate ? 0.5 * (rate + last_rate_[k]) : rate;
    const double di = integrate ? i - last_current_[k] : 0.0;
    const double r_u = u_prev[k] - m_.motor_resistance * i_mean - m_.back_emf_constant * m_.gear_ratio * rate_mean -
                       p_.motor_inductance * di / dt;
    d_.voltage_residual[k] = r_u;
    const double abs_ru = std::abs(r_u);
    peaks_.runaway = std::max(peaks_.runaway, Ratio(abs_ru, p_.voltage_residual));
    runaway_for_[k] = abs_ru > p_.voltage_residual ? runaway_for_[k] + dt : 0.0;
    const bool still = std::abs(rate) < p_.stuck_rate;
    if (still) peaks_.stuck = std::max(peaks_.stuck, Ratio(std::abs(i), stuck_current_));
    stuck_for_[k] = (still && std::abs(i) > stuck_current_) ? stuck_for_[k] + dt : 0.0;

    // Weak drive: the torque the motion took against the torque the current should give.
    const double w_m = m_.gear_ratio * rate;
    const double w_prev = w_f_[k];
    i_f_[k] += a * (i - i_f_[k]);
    w_f_[k] += a * (w_m - w_f_[k]);
    fr_f_[k] += a * (m_.viscous_friction * w_m + std::copysign(friction_, w_m) - fr_f_[k]);
    const bool slipping =
        std::abs(rate) > p_.weak_min_rate && (slip_for_[k] == 0.0 || (rate > 0.0) == (last_rate_[k] > 0.0));
    slip_for_[k] = slipping ? slip_for_[k] + dt : 0.0;
    bool weak = false, tested = false;
    if (watch_weak && slip_for_[k] > 3.0 * p_.weak_filter_time && std::abs(i_f_[k]) > weak_current_) {
      const double drive_torque = m_.torque_constant * i_f_[k];
      const double inertial = p_.rotor_inertia * (w_m - w_prev) * inv_accel;
      if (std::abs(inertial) <= p_.weak_max_inertial_share * std::abs(drive_torque)) {
        tested = true;
        const double sign = w_m > 0.0 ? 1.0 : -1.0;
        const double ratio = (inertial + fr_f_[k] + sign * friction_offset_[k]) / drive_torque;
        // The test decides only once the drive's friction has been learned over friction_learn_start;
        // from then on it is learned only from ticks that raise no suspicion (math.md §5.1.3).
        const bool settled = !learning() || learn_for_[k] >= p_.friction_learn_start;
        if (settled) {
          peaks_.weak = std::max(peaks_.weak, Ratio(1.0 - ratio, 1.0 - p_.weak_torque_ratio));
          weak = ratio < p_.weak_torque_ratio;
        }
        if (!settled || (!weak && weak_for_[k] == 0.0))
          LearnFriction(k, (drive_torque - inertial - fr_f_[k]) * sign, dt);
        if (weak && weak_for_[k] + dt >= p_.weak_persistence) d_.torque_ratio = ratio;
      }
    }
    // While the test pauses its evidence is held, for at most weak_max_pause (math.md §5.1.1).
    weak_pause_[k] = tested ? 0.0 : weak_pause_[k] + dt;
    if (tested || weak_pause_[k] > p_.weak_max_pause) weak_for_[k] = weak ? weak_for_[k] + dt : 0.0;
    if (watch_weak) peaks_.weak_time = std::max(peaks_.weak_time, Ratio(weak_for_[k], p_.weak_persistence));
    peaks_.runaway_time = std::max(peaks_.runaway_time, Ratio(runaway_for_[k], p_.persistence));
    peaks_.stuck_time = std::max(peaks_.stuck_time, Ratio(stuck_for_[k], p_.persistence));
    // The runaway test first: a runaway drive blocked by the mechanism also looks stuck.
    const DriveFaultClass kind = runaway_for_[k] >= p_.persistence     ? DriveFaultClass::kRunaway
                                 : stuck_for_[k] >= p_.persistence     ? DriveFaultClass::kStuck
                                 : weak_for_[k] >= p_.weak_persistence ? DriveFaultClass::kWeak
                                                                       : DriveFaultClass::kNone;
    if (kind != DriveFaultClass::kNone && !(kind == DriveFaultClass::kWeak && !watch_weak)) {
      d_.kind = kind;
      d_.drive = k;
      d_.time = s.t;
      if (kind != DriveFaultClass::kWeak) break;
    }
  }
  last_current_ = s.motor_current;
  last_rate_ = s.theta_rate;
  have_last_ = true;
  return d_;
}

}  // namespace swan

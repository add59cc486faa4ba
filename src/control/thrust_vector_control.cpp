#include "swan/control/thrust_vector_control.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "swan/common/bounds_check.hpp"

namespace swan {
namespace {

/// The parameters, once they are inside the bounds their Visit declares (the YAML loader checks
/// the same bounds; params built in C++ or Python are checked here).
const TvcParams& CheckedParams(const TvcParams& p) {
  std::vector<Violation> bad;
  CheckBounds("controller", p, bad);
  if (!bad.empty()) {
    const Violation& v = bad.front();
    throw std::invalid_argument("ThrustVectorControl: " + v.key + " = " + v.value + " " + v.allowed);
  }
  return p;
}

}  // namespace

ThrustVectorControl::ThrustVectorControl(const WristModel& wrist, const TvcParams& p)
    : p_(CheckedParams(p)), allocator_(wrist, p.allocation), balance_(p.duct, p.model) {}

void ThrustVectorControl::Start(const SensorData& s) {
  held_leg_ = -1;
  held_solved_ = true;
  allocator_.Reset(s.theta);
  balance_.Reset();
  servo_state_ = {};
  servo_out_ = {};
  counters_ = {};
  duct_rate_ff_ = duct_rate_roll_ = 0.0;
  // The FK torsion is the duct angle seen from the rolled hull, σ − ϑ (math.md §3.4 item 3).
  const FkResult fk = SolveFk(allocator_.wrist(), s.theta);
  duct_angle_ff_ = fk.status == FkStatus::kNotConverged ? 0.0 : fk.duct_angle + s.roll;
  duct_angle_roll_ = 0.0;
}

void ThrustVectorControl::SetDemand(const Deflection& d, double prop_speed_ref) {
  demand_ = d;
  prop_speed_ref_ = prop_speed_ref;
}

void ThrustVectorControl::OverrideDuctRate(double duct_rate) {
  rate_override_ = true;
  override_rate_ = duct_rate;
}

void ThrustVectorControl::ReleaseDuctRate() { rate_override_ = false; }

void ThrustVectorControl::HoldDrive(int leg) {
  if (leg < 0 || leg > 2) return;
  held_leg_ = leg;
  duct_angle_ff_ = duct_angle();
  duct_angle_roll_ = 0.0;
  duct_rate_ff_ = duct_rate_roll_ = 0.0;
}

void ThrustVectorControl::UpdateVehicle(const SensorData& s, double dt) {
  if (held_leg_ >= 0) return;  // the duct angle follows the held joint (TickServo)
  if (rate_override_) {
    duct_rate_ff_ = override_rate_;
    duct_rate_roll_ = 0.0;
    return;
  }
  LimitStatus ls{};
  const double tilt = ToTiltAzimuth(ApplyTiltLimit(allocator_.wrist(), demand_, &ls)).tilt;
  const TorqueBalanceOutput& tb = balance_.Update(s.prop_speed, s.roll, s.w_b.x(), tilt, dt);
  if (tb.clamped) ++counters_.duct_rate_clamped;
  duct_rate_ff_ = tb.rate_ff;
  duct_rate_roll_ = tb.rate_roll;
}

void ThrustVectorControl::TickServo(const SensorData& s, double dt, ActuatorCommand& out) {
  if (held_leg_ >= 0) {
    // σ such that the command leaves the held joint where it is (math.md §3.4.1).
    LimitStatus ls{};
    const HeldJointDuct h = SolveDuctForHeldJoint(allocator_.wrist(), ApplyTiltLimit(allocator_.wrist(), demand_, &ls),
                                                  s.roll, held_leg_, s.theta(held_leg_), duct_angle_ff_);
    held_solved_ = h.ok;
    if (h.ok) {
      duct_angle_ff_ = h.duct_angle;
    } else {
      ++counters_.held_unreachable;
    }
  } else if (dt > 0.0) {
    // σ = σ_n + σ_ϑ, integrated separately (math.md §3.4, D2).
    duct_angle_ff_ += duct_rate_ff_ * dt;
    duct_angle_roll_ += duct_rate_roll_ * dt;
  }
  const AllocationOutput& a = allocator_.Update(demand_, duct_angle(), s.roll, dt);
  counters_.allocation = allocator_.counters();

  bool any_saturated = false;
  for (int i = 0; i < 3; ++i) {
    servo_out_[static_cast<std::size_t>(i)] = StepServo(p_.servo, p_.model, a.theta_ref(i), a.theta_ref_rate(i),
                                                        s.theta(i), dt, servo_state_[static_cast<std::size_t>(i)]);
    out.motor_voltage(i) = servo_out_[static_cast<std::size_t>(i)].voltage;
    out.drive_enabled[static_cast<std::size_t>(i)] = i != held_leg_;
    if (i == held_leg_) out.motor_voltage(i) = 0.0;
    any_saturated = any_saturated || servo_out_[static_cast<std::size_t>(i)].saturated;
  }
  ++counters_.servo_steps;
  if (any_saturated) ++counters_.servo_saturated;
  out.prop_speed = prop_speed_ref_;
}

void ThrustVectorControl::FillTelemetry(ControlTelemetry& t) const {
  const AllocationOutput& a = allocator_.output();
  t.delta_d_ref = a.limited.delta_d;
  t.delta_r_ref = a.limited.delta_r;
  if (!(a.limited.delta_d == axis_of_.delta_d && a.limited.delta_r == axis_of_.delta_r)) {
    axis_of_ = a.limited;
    axis_ref_ = ThrustAxisBody(axis_of_);
  }
  t.thrust_axis_ref = axis_ref_;
  t.theta_ref = a.theta_ref;
  t.duct_angle_ref = duct_angle();
  t.duct_rate_ref = duct_rate();
}

}  // namespace swan

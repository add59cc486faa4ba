#include "swan/control/allocation.hpp"

#include <algorithm>
#include <cmath>

namespace swan {

ThrustAllocator::ThrustAllocator(const WristModel& wrist, const AllocationParams& p) : wrist_(wrist), p_(p) {
  Reset(wrist_.theta_home());
}

void ThrustAllocator::Reset(const Vec3& theta_measured) {
  out_ = AllocationOutput{};
  out_.theta_ref = theta_measured;
  cache_valid_ = false;
  ik_carry_ = ThrustIkCarry{};
  counters_ = AllocationCounters{};
}

const AllocationOutput& ThrustAllocator::Update(const Deflection& request, double duct_angle, double roll, double dt) {
  ++counters_.steps;
  const bool same =
      cache_valid_ && request.delta_d == cached_request_.delta_d && request.delta_r == cached_request_.delta_r;
  if (!same) {
    cached_request_ = request;
    out_.limited = ApplyTiltLimit(wrist_, request, &cached_limit_);
    cached_axis_ = PrepareThrustAxis(out_.limited);
    cache_valid_ = true;
  }
  out_.limit = cached_limit_;
  if (out_.limit == LimitStatus::kClamped) ++counters_.clamped;

  // math.md §3.4 (D2): θ_i* = θ_i^IK(Tilt(a_L − σ, ε)) + σ − ϑ, unwrapped leg by leg next to
  // the previous reference so the multi-turn set-points stay continuous.
  const Vec3 prev = out_.theta_ref;
  const IkResult ik = SolvePreparedThrustIk(wrist_, cached_axis_, duct_angle, roll, &prev, &ik_carry_);
  out_.ik = ik.status;
  if (ik.status != IkStatus::kOk) ++counters_.scaled_back;

  if (dt <= 0.0) {
    out_.rate_limited = false;
    out_.theta_ref_rate.setZero();
    return out_;
  }

  // Joint rate limit: scale the whole step so the three references move together (a per-joint
  // clamp would bend the path of the thrust axis).
  Vec3 step = ik.theta - prev;
  const double max_step = p_.joint_rate_max * dt;
  const double largest = step.cwiseAbs().maxCoeff();
  out_.rate_limited = largest > max_step;
  if (out_.rate_limited) {
    step *= max_step / largest;
    ++counters_.rate_limited;
  }
  out_.theta_ref = prev + step;

  const Vec3 raw_rate = step / dt;
  if (p_.rate_filter_time > 0.0) {
    const double gain = 1.0 - rate_decay_(dt, p_.rate_filter_time);
    out_.theta_ref_rate += gain * (raw_rate - out_.theta_ref_rate);
  } else {
    out_.theta_ref_rate = raw_rate;
  }
  return out_;
}

}  // namespace swan

#pragma once
/// Thrust-command allocation, the paper's TCS (math.md §3.4, §8 step 5): a requested thrust
/// direction in the roll-free frame, the duct angle σ and the measured roll ϑ → the three joint
/// references θ_i* by the exact three-term command (D2), continuously unwrapped and rate limited,
/// plus the reference joint rates θ̇_i* for the servo feed-forward.
#include <cstdint>

#include "swan/common/decay.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// Result of one allocation step.
struct AllocationOutput {
  Deflection limited{};               ///< request after the wrist's tilt limit [rad]
  Vec3 theta_ref{Vec3::Zero()};       ///< θ_i* after unwrapping and rate limiting [rad]
  Vec3 theta_ref_rate{Vec3::Zero()};  ///< θ̇_i* (filtered finite difference) [rad/s]
  LimitStatus limit{LimitStatus::kInside};
  IkStatus ik{IkStatus::kOk};
  bool rate_limited{false};  ///< the step was scaled to respect joint_rate_max
};

/// How often each limit acted since Reset().
struct AllocationCounters {
  std::int64_t steps{0};
  std::int64_t clamped{0};       ///< tilt limit (cone/box) acted
  std::int64_t scaled_back{0};   ///< IK scaled the tilt back (unreachable / near singular)
  std::int64_t rate_limited{0};  ///< joint rate limit acted
};

class ThrustAllocator {
 public:
  ThrustAllocator(const WristModel& wrist, const AllocationParams& p);

  /// Starts from the measured joint angles (multi-turn), zero reference rate.
  void Reset(const Vec3& theta_measured);

  /// One servo-rate step. request: (δd*, δr*) in the roll-free frame [rad]; duct_angle σ
  /// [rad, multi-turn, roll-free frame]; roll ϑ [rad]; dt [s] (dt ≤ 0 holds the reference).
  /// Never allocates, never throws.
  const AllocationOutput& Update(const Deflection& request, double duct_angle, double roll, double dt);

  const AllocationOutput& output() const { return out_; }
  const AllocationCounters& counters() const { return counters_; }
  const WristModel& wrist() const { return wrist_; }

 private:
  WristModel wrist_;
  AllocationParams p_;
  AllocationOutput out_;
  AllocationCounters counters_;
  // The last request, its limited value and its trigonometry: a request changes at the vehicle
  // rate, the allocator runs at the servo rate.
  Deflection cached_request_{};
  ThrustAxisTrig cached_axis_{};
  LimitStatus cached_limit_{LimitStatus::kInside};
  bool cache_valid_{false};
  DecayFactor rate_decay_;  // exp(−dt/T) of the reference-rate filter
  ThrustIkCarry ik_carry_;  // σ and orientation-term trigonometry carried between ticks
};

}  // namespace swan

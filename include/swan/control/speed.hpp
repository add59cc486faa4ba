#pragma once
/// Speed control: thrust from a surge-speed set-point, then the propeller speed set-point
/// (math.md §4.1, §6.4, §8 item 3).
///   T* = d2x·v*|v*| + K_p (v* − u) + K_i ∫(v* − u) dt,   T_min ≤ T* ≤ T_max,  T_min = −r·T_max
///   n* = sgn(T*) sqrt(|T*| / (ρ D⁴ K_T))
/// The feed-forward is the steady-state drag at the set-point (the controller's own d2x).
/// Reverse thrust (T* < 0) is what brakes the vehicle: drag alone never stops it (math.md §6.4).
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/control/min_speed.hpp"

namespace swan {

/// Speed loop gains and thrust limits (YAML `controller.speed`).
struct SpeedParams {
  double kp{100.0};           ///< proportional gain [N/(m/s)]
  double ki{60.0};            ///< integral gain [N/m]
  double thrust_max{100.0};   ///< T_max [N]
  double reverse_ratio{0.5};  ///< T_min = −reverse_ratio·T_max
  double integral_max{30.0};  ///< clamp of the integral contribution |K_i ∫e| [N]

  template <class V>
  void Visit(V& v) {
    v.Field("kp", kp,
            {.unit = "N/(m/s)",
             .bounds = ranges::Gain(true),
             .doc = "proportional gain on the surge-speed error",
             .source = "docs/guidance.md §3"});
    v.Field("ki", ki,
            {.unit = "N/m",
             .bounds = ranges::Gain(true),
             .doc = "integral gain on the surge-speed error",
             .source = "docs/guidance.md §3"});
    v.Field("thrust_max", thrust_max,
            {.unit = "N",
             .bounds = ranges::Force(false),
             .doc = "largest forward thrust the speed loop may command",
             .source = "paper"});
    v.Field("reverse_ratio", reverse_ratio,
            {.unit = "",
             .bounds = {0.0, 1.0},
             .doc = "largest reverse thrust as a fraction of thrust_max (braking); 0 disables reverse thrust",
             .source = "math.md §4.1 (K_T,rev ~ 0.5 K_T)",
             .range_source =
                 "a fraction of the forward thrust: a screw gives less astern than ahead (K_T,rev about 0.5 K_T)"});
    v.Field("integral_max", integral_max,
            {.unit = "N",
             .bounds = ranges::Force(true),
             .doc = "limit of the integral term's thrust contribution (anti-windup)",
             .source = "docs/guidance.md §3"});
  }
};

/// Propeller speed that gives thrust T in open water, n = sgn(T) sqrt(|T|/(ρ D⁴ K_T)) [rev/s].
double PropSpeedForThrust(const VehicleModelParams& m, double thrust);

struct SpeedOutput {
  double thrust{0.0};      ///< T* after limits [N]
  double prop_speed{0.0};  ///< n* [rev/s]
  bool saturated{false};   ///< T* hit T_max or T_min
};

/// PI speed loop with drag feed-forward and anti-windup (the integrator holds while saturated).
class SpeedController {
 public:
  SpeedController(const SpeedParams& p, const VehicleModelParams& m) : p_(p), m_(m) {}
  void Reset() { integral_ = 0.0; }
  /// speed_ref v* and measured surge speed u [m/s]; freeze holds the integrator.
  SpeedOutput Update(double speed_ref, double speed, double dt, bool freeze = false);
  /// A fixed thrust (e.g. the manoeuvring thrust while the target is behind); integrator held.
  SpeedOutput Fixed(double thrust) const;
  double thrust_min() const { return -p_.reverse_ratio * p_.thrust_max; }
  double integral() const { return integral_; }
  const SpeedParams& params() const { return p_; }

 private:
  SpeedParams p_;
  VehicleModelParams m_;
  double integral_{0.0};  ///< ∫(v* − u) dt [m]
};

}  // namespace swan

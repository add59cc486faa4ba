#pragma once
/// Set-point shaping for the attitude blocks (docs/guidance.md §2.5, math.md §8 step 1b): a
/// second-order reference model between the guidance and each attitude block,
///   r̈_f = ω_n² (r − r_f) − 2 ζ ω_n ṙ_f,
/// so that a set-point that jumps (a waypoint switch, a new docking leg) reaches the block as a
/// smooth angle. The loop itself (its margins) is unchanged: only the set-point path is filtered
/// (a two-degree-of-freedom controller). The discrete step is exact for the set-point held over
/// the step (zero-order hold), and the newest set-point acts over the step that ends at the
/// current sample, so the filter adds no sample of delay.
#include <Eigen/Core>

#include "swan/common/params.hpp"

namespace swan {

/// YAML `controller.attitude.reference`. ω_n = 0 turns the model off (set-points pass as given).
struct AttitudeReferenceParams {
  double omega_n{0.0};  ///< natural frequency ω_n [rad/s]; 0: off
  double zeta{1.0};     ///< damping ratio ζ

  bool enabled() const { return omega_n > 0.0; }

  template <class V>
  void Visit(V& v) {
    v.Field("omega_n", omega_n,
            {.unit = "rad/s",
             .bounds = {0.0, 50.0},
             .doc = "natural frequency of the second-order reference model that shapes the heading and pitch "
                    "set-points before the attitude blocks (0: off, set-points pass unfiltered)",
             .source = "docs/guidance.md §2.5",
             .range_source = "0 turns it off; above 50 rad/s the model is faster than the drive servo loop (about "
                             "70 rad/s) and shapes nothing the wrist could follow (docs/guidance.md §2.5)"});
    v.Field("zeta", zeta,
            {.unit = "",
             .bounds = {0.0, 5.0, true, false},
             .doc = "damping ratio of the reference model (1: critically damped, no overshoot)",
             .source = "docs/guidance.md §2.5",
             .range_source = "positive, or the model would not settle; beyond 5 one pole is so slow that the set-point "
                             "is never reached in a mission (docs/guidance.md §2.5)"});
  }
};

/// One reference model (heading or pitch). Allocation-free after construction.
class ReferenceModel {
 public:
  /// `angle`: the set-point is an angle on the circle (heading): the model moves towards the
  /// nearest equivalent of r and its output is wrapped to (−π, π].
  ReferenceModel(const AttitudeReferenceParams& p, bool angle) : p_(p), angle_(angle) {}
  bool enabled() const { return p_.enabled(); }
  bool initialised() const { return initialised_; }
  /// Forget the state: the next Step or Follow starts the model again.
  void Reset() { initialised_ = false; }
  /// Puts the model on the measured angle [rad] and its rate [rad/s] (while the block is bypassed,
  /// and so the first shaped set-point starts where the vehicle is).
  void Follow(double value, double rate);
  /// Advances by dt [s] with set-point r [rad] held over the step; returns the shaped set-point.
  /// Before any Follow the model starts at r at rest.
  double Step(double r, double dt);
  double value() const { return x_[0]; }
  double rate() const { return x_[1]; }

 private:
  void Discretise(double dt);

  AttitudeReferenceParams p_;
  bool angle_;
  bool initialised_{false};
  Eigen::Vector2d x_{Eigen::Vector2d::Zero()};  ///< (r_f, ṙ_f)
  double dt_{-1.0};                             ///< the dt Φ and Γ belong to
  Eigen::Matrix2d phi_{Eigen::Matrix2d::Identity()};
  Eigen::Vector2d gamma_{Eigen::Vector2d::Zero()};
};

}  // namespace swan

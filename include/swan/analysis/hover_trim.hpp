#pragma once
/// Hovering at rest over the ground in a steady uniform current (docs/linearization.md §8,
/// math.md §7.2): the trim of the hull + thrust-vector model of trim.hpp with the velocity over
/// ground zero, so that the water flows past the hull at −c, and the largest current across the
/// hull that a preset heading can hold.
#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <string_view>

#include "swan/analysis/trim.hpp"
#include "swan/plant/plant.hpp"

namespace swan {

/// How the heading of the hover is chosen.
enum class HoverHeading {
  kPreset,       ///< the heading is given (HoverTrimRequest::heading)
  kIntoCurrent,  ///< weathervaning: the heading that puts the horizontal current dead ahead
};

/// Free variables of the hover trim, in the order of HoverTrimResult::free_values.
inline constexpr std::array<std::string_view, 6> kHoverFreeNames{"pitch",   "roll",    "n",
                                                                 "delta_d", "delta_r", "roll_torque"};

struct HoverTrimRequest {
  Eigen::Vector3d current_earth{Eigen::Vector3d::Zero()};  ///< c, water velocity in {0} (y up) [m/s]
  double heading{0.0};                                     ///< φ when kPreset [rad]
  HoverHeading heading_mode{HoverHeading::kPreset};
  /// Largest |τ_roll| the duct can add beyond its balance [N·m] (∞: unbounded). The CLI passes the
  /// duct's K_d σ̇max² (duct.k_d, controller.tvc.duct.duct_rate_max): RollTorqueBound.
  double max_roll_torque{std::numeric_limits<double>::infinity()};
  /// Start Newton from this (pitch, roll, n, δd, δr, τ_roll) instead of the built-in guess
  /// (a continuation, e.g. the previous point of a scan).
  bool use_guess{false};
  Eigen::Matrix<double, 6, 1> guess{Eigen::Matrix<double, 6, 1>::Zero()};
};

struct HoverTrimResult {
  bool ok{false};
  std::string reason;                    ///< why no trim was returned (empty when ok), naming the limiting quantity
  VehicleState x{VehicleState::Zero()};  ///< (u, v, w) = 0 over ground, rates 0, the trim attitude
  VehicleInput u{VehicleInput::Zero()};
  Eigen::Vector3d current_earth{Eigen::Vector3d::Zero()};
  Eigen::Vector3d relative_velocity{Eigen::Vector3d::Zero()};  ///< ν_r = −R_0bᵀ c, body axes [m/s]
  double heading{0.0};                                         ///< φ [rad] (given or chosen)
  Eigen::Matrix<double, 6, 1> free_values{Eigen::Matrix<double, 6, 1>::Zero()};  ///< kHoverFreeNames
  double pitch{0.0}, roll{0.0};                                                  ///< ψ, ϑ [rad]
  double delta_d{0.0}, delta_r{0.0};                                             ///< [rad]
  double prop_speed{0.0};   ///< n [rev/s] (negative: reverse thrust)
  double roll_torque{0.0};  ///< τ_roll along t_b beyond the duct's balance [N·m]
  double thrust{0.0};       ///< T [N]
  double residual{0.0};     ///< max |(u̇, v̇, ẇ, ṗ, q̇, ṙ)| at the solution (SI)
  int iterations{0};
};

/// The heading that puts the horizontal part of c dead ahead (x_b against the flow), φ =
/// atan2(c_z, −c_x); 0 when c has no horizontal part.
double IntoCurrentHeading(const Eigen::Vector3d& current_earth);

/// Newton on the six balances (u̇, v̇, ẇ, ṗ, q̇, ṙ) = 0 of VehicleDerivative at zero velocity over
/// ground with the plant's current term, in the six free variables kHoverFreeNames; heading
/// given or into the current, n* = n. Refuses (ok = false, reason) when Newton does not
/// converge, or the solution needs |ψ| or |ϑ| ≥ 90°, |δd| > delta_d_max, |δr| > delta_r_max, a
/// tilt beyond the wrist's active limit, |n| > propeller.max_speed or |τ_roll| > max_roll_torque.
HoverTrimResult FindHoverTrim(const PlantModel& m, const HoverTrimRequest& request);

/// The current components at heading φ: `along` flows from dead ahead (towards −x_b when level),
/// `cross` towards starboard (+z_b when level), `vertical` up.
Eigen::Vector3d CurrentAtHeading(double heading, double along, double cross, double vertical = 0.0);

struct HoldableCrossCurrent {
  bool ok{false};            ///< false: not even cross = 0 holds (reason says why)
  double along{0.0};         ///< the along-axis (head) component scanned at [m/s]
  double cross_max{0.0};     ///< largest |cross| with a trim, to `tolerance` [m/s]
  bool bounded{true};        ///< false: every cross current up to `cross_hi` holds
  std::string reason;        ///< the refusal just beyond cross_max (the limiting quantity)
  HoverTrimResult at_limit;  ///< the trim at cross_max
  int trims{0};              ///< hover trims solved
};

/// The duct's roll-torque authority K_d σ̇max² [N·m] (math.md §4.2) for a duct-rate limit [rad/s].
double RollTorqueBound(const PlantModel& m, double duct_rate_max);

/// Scan (steps of cross_hi/40, each trim started from the last one held, i.e. continuation from
/// the trim with no cross current) then bisection to `tolerance` over the cross component at a
/// preset heading and a given along component, |τ_roll| ≤ max_roll_torque.
HoldableCrossCurrent LargestHoldableCrossCurrent(const PlantModel& m, double heading, double along,
                                                 double max_roll_torque, double cross_hi = 1.0,
                                                 double tolerance = 1e-4);

}  // namespace swan

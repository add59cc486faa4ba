#pragma once
/// Can the vehicle hold P0 at a preset final heading in the estimated current? (math.md §6.8,
/// docs/guidance.md §12.3). At rest the only lateral force is the deflected thrust, which also
/// turns the hull, so the preset hold of math.md §6.6 carries a current across the final heading
/// only up to what its pacing strokes push sideways. The prediction compares the navigation
/// estimate's cross component with that limit; the supervisor makes it once, on the braking leg
/// at the target's height while the vehicle still moves and the current is observable.
#include "swan/common/signals.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/mission_params.hpp"

namespace swan {

/// The preset hold's sideways authority (math.md §6.6): pacing thrust at most kPaceMax, the hull
/// turned by at most kHoldOffsetShare of the heading tolerance.
inline constexpr double kPaceMax = 0.4;          ///< [N] largest pacing thrust
inline constexpr double kHoldOffsetShare = 0.5;  ///< share of the heading tolerance the hold steers sideways with

/// The estimated water current's component across a horizontal axis of course χ (left positive),
/// its 1-sigma, and whether the estimate says there is a current there at all: above both 5 mm/s
/// and twice its own 1-sigma.
struct CrossCurrent {
  double across{0.0};  ///< [m/s]
  double sigma{0.0};   ///< [m/s]
  bool present{false};
};
CrossCurrent EstimatedCrossCurrent(const SensorData& s, double course);

/// The largest steady current across the final heading the preset hold carries at rest [m/s]:
/// the lateral drag d2y·c⊥² against the pacing's sideways push kPaceMax·sin β, β the steering
/// offset, sqrt(kPaceMax·sin β / d2y).
double PresetHoldCrossLimit(const DockParams& d, const VehicleModelParams& vehicle);

/// The verdict on one docking, made on the braking leg from the navigation estimate.
struct PresetHoldPrediction {
  bool evaluated{false};     ///< made (preset heading, braking leg reached at the target's height)
  bool feasible{true};       ///< not clearly beyond the limit: |across| − kσ ≤ limit
  double across{0.0};        ///< estimated current across φ0 [m/s] (left positive)
  double sigma{0.0};         ///< its 1-sigma [m/s]
  double limit{0.0};         ///< PresetHoldCrossLimit [m/s]
  double into_heading{0.0};  ///< the heading with the nose into the estimated current [rad]
  double change{0.0};        ///< |into_heading − φ0| [rad]
};
/// On the braking leg the estimate gets the benefit of the doubt: refused only beyond
/// kPredictionSigmas of its own 1-sigma, since the filter's cross-current error in still water
/// reaches about twice its 1-sigma.
inline constexpr double kPredictionSigmas = 2.0;
PresetHoldPrediction PredictPresetHold(const SensorData& s, double final_heading, const DockParams& d,
                                       const VehicleModelParams& vehicle, double sigmas = kPredictionSigmas);

}  // namespace swan

// The preset-heading hold's feasibility in a current (math.md §6.8).
#include "swan/control/docking_feasibility.hpp"

#include <algorithm>
#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/control/guidance.hpp"

namespace swan {

namespace {
constexpr double kCurrentFloor = 0.005;  // [m/s] a cross current below this (or within kPredictionSigmas) is not named
}  // namespace

CrossCurrent EstimatedCrossCurrent(const SensorData& s, double course) {
  const Vec2 c = ToPlane(s.current_0);  // world (X0, −Z0): the docking plane
  const Vec2 n = LeftNormal(course);
  CrossCurrent out;
  out.across = c.dot(n);
  out.sigma = std::hypot(s.sigma_current.x() * n.x(), s.sigma_current.z() * n.y());
  out.present = std::abs(out.across) > std::max(kCurrentFloor, kPredictionSigmas * out.sigma);
  return out;
}

double PresetHoldCrossLimit(const DockParams& d, const VehicleModelParams& vehicle) {
  const double side = kPaceMax * std::sin(kHoldOffsetShare * d.heading_tolerance);
  return std::sqrt(side / vehicle.d2y);
}

PresetHoldPrediction PredictPresetHold(const SensorData& s, double final_heading, const DockParams& d,
                                       const VehicleModelParams& vehicle, double sigmas) {
  const CrossCurrent cc = EstimatedCrossCurrent(s, final_heading);
  PresetHoldPrediction p;
  p.evaluated = true;
  p.across = cc.across;
  p.sigma = cc.sigma;
  p.limit = PresetHoldCrossLimit(d, vehicle);
  p.feasible = std::abs(cc.across) - sigmas * cc.sigma <= p.limit;
  const Vec2 c = ToPlane(s.current_0);
  p.into_heading = c.norm() > 0.0 ? Bearing(-c) : final_heading;  // the nose against the flow
  p.change = std::abs(WrapPi(p.into_heading - final_heading));
  return p;
}

}  // namespace swan

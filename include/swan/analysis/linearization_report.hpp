#pragma once
/// What `swan linearize` computes and writes (docs/linearization.md §7): the trim of steady
/// straight flight, the vehicle linearised about it with its step-size study and modes, and the
/// two attitude loops at that trim. One builder for the CLI and the Python binding.
#include <array>
#include <string>
#include <vector>

#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/hover_trim.hpp"
#include "swan/analysis/trim.hpp"
#include "swan/analysis/vehicle_linear.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

struct LinearizationRequest {
  double speed{1.0};      ///< U [m/s]
  double climb_deg{0.0};  ///< flight-path angle, > 0 climbing [deg] (kept in degrees as given)
  TrimBranch branch{TrimBranch::kLow};
};

/// One attitude loop at the trim: the block's gains as scheduled at the trim thrust, and the loop
/// broken at its deflection command with the default LoopTiming (one-sample delay).
struct TrimAttitudeLoop {
  AttitudeAxis axis{AttitudeAxis::kHeading};
  AttitudeBlockParams gains;
  std::vector<double> characteristic;               ///< ContinuousCharacteristic (pure derivative)
  std::vector<std::complex<double>> sampled_poles;  ///< Poles(DiscreteAttitudeLoop) [1/s]
  StateSpace open_loop;                             ///< AttitudeOpenLoop: closed by u = r − y, those poles
};

struct LinearizationReport {
  LinearizationRequest request;
  TrimResult trim;  ///< trim.ok false: nothing below is filled (trim.reason says why)
  LinearModel vehicle;
  StepStudy study;
  std::vector<Mode> modes;
  double schedule_factor{1.0};
  std::array<TrimAttitudeLoop, 2> loops;  ///< heading, pitch
};

/// Trims, linearises (LinearizeVehicleWithStudy) and builds the attitude loops.
LinearizationReport BuildLinearization(const ScenarioModel& model, const LinearizationRequest& request);

/// linearization.json (docs/linearization.md §7) of a report whose trim succeeded; `scenario` is
/// the name written under "scenario" (the path or preset:NAME as given).
std::string LinearizationJsonText(const LinearizationReport& r, const std::string& scenario);

/// `swan linearize --hover` (docs/linearization.md §8): the hover trim in a current, the vehicle
/// linearised about it (with that current) and its modes. No attitude loops: at rest their
/// authority scales with a thrust that may be zero.
struct HoverLinearizationReport {
  HoverTrimRequest request;
  HoverTrimResult trim;  ///< trim.ok false: nothing below is filled (trim.reason says why)
  LinearModel vehicle;
  StepStudy study;
  std::vector<Mode> modes;
};

HoverLinearizationReport BuildHoverLinearization(const ScenarioModel& model, const HoverTrimRequest& request);

/// The request `swan linearize --hover` and `swan.linearize_hover` build: the current given, or
/// the scenario's environment.current when `current` is null; the preset heading [deg] or the
/// heading into the current; the duct's roll-torque bound (RollTorqueBound).
HoverTrimRequest HoverRequestFor(const ScenarioModel& model, const Eigen::Vector3d* current, double heading_deg,
                                 bool into_current);

/// linearization.json of a hover report whose trim succeeded: "trim" holds the hover trim with
/// "kind": "hover" and the names of its free variables.
std::string HoverLinearizationJsonText(const HoverLinearizationReport& r, const std::string& scenario);

}  // namespace swan

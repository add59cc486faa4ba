#pragma once
/// The heading and pitch loops of a scenario as margin reports (docs/analysis.md §8): at each
/// requested speed, the level trim (low branch), the vehicle linearised about it, the attitude
/// block's gains as the controller schedules them at the trim thrust, and the loop broken at the
/// block's deflection command (AttitudeOpenLoop), with and without a one-sample delay.
#include <string>
#include <vector>

#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/loop_report.hpp"
#include "swan/control/attitude.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

/// The factor the controller multiplies both blocks' outputs by at thrust T:
/// min(schedule_max, max(1, schedule_thrust / T)), 1 when scheduling is off (math.md §8).
double AttitudeScheduleFactor(const AttitudeParams& a, double thrust);

/// First-order lag standing for the wrist servo in the attitude loops [s] (docs/analysis.md §8).
inline constexpr double kAttitudeServoLag = 0.03;

struct AttitudeReports {
  std::vector<LoopReport> loops;
  std::vector<std::string> refused;  ///< one line per speed without a level trim, with the reason
};

/// The names of the wrist models of `swan margins --wrist` (and swan.margins(wrist=)).
inline constexpr const char* kWristLag = "lag";
inline constexpr const char* kWristServoLoop = "servo-loop";
/// The wrist model named `name` (kWristServoLoop, else the lag); the caller checks the name.
inline ServoModel WristModelFromName(const std::string& name) {
  return name == kWristServoLoop ? ServoModel::kLinearisedLoop : ServoModel::kFirstOrderLag;
}

/// heading_U<speed> and pitch_U<speed> (and *_delay1) for each speed [m/s] through the water.
/// `wrist`: the wrist between δ* and δ as the kAttitudeServoLag lag (default) or as the drive
/// servo's linearised closed loop of the scenario (ScenarioServoClosedLoop, docs/analysis.md §8.2).
AttitudeReports AttitudeLoopReports(const ScenarioModel& model, const std::vector<double>& speeds,
                                    ServoModel wrist = ServoModel::kFirstOrderLag);

}  // namespace swan

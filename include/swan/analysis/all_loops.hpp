#pragma once
/// Every loop `swan margins` reports (docs/analysis.md §4, §8): the drive servo loops, then the
/// heading and pitch loops at each speed, then the speed and roll/duct loops at each speed
/// (docs/analysis.md §8.1). One list for the CLI and the Python binding.
#include <string>
#include <vector>

#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/loop_report.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

struct LoopReports {
  std::vector<LoopReport> loops;     ///< ServoLoopReports, AttitudeLoopReports, SpeedRollLoopReports
  std::vector<std::string> refused;  ///< a speed without a level trim, or a roll loop without authority
};

/// Each loop family appends its reports (one call each); `speeds` [m/s] are those of the
/// attitude loops' level trims; `wrist` the attitude loops' wrist model (AttitudeLoopReports).
LoopReports AllLoopReports(const ScenarioModel& model, const std::vector<double>& speeds,
                           ServoModel wrist = ServoModel::kFirstOrderLag);

}  // namespace swan

#pragma once
/// Every loop `swan margins` reports (docs/analysis.md §4, §8): the drive servo loops, then the
/// heading and pitch loops at each speed. One list for the CLI and the Python binding.
#include <string>
#include <vector>

#include "swan/analysis/loop_report.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

struct LoopReports {
  std::vector<LoopReport> loops;     ///< ServoLoopReports, then AttitudeLoopReports
  std::vector<std::string> refused;  ///< one line per speed without a level trim (left out of `loops`)
};

/// Each loop family appends its reports (one call each); `speeds` [m/s] are those of the
/// attitude loops' level trims.
LoopReports AllLoopReports(const ScenarioModel& model, const std::vector<double>& speeds);

}  // namespace swan

#pragma once
/// One analysed loop as `swan margins` reports it, and the margins.json text of a list of them
/// (analysis.md §4). Every loop family appends its reports to one list (ServoLoopReports, ...).
#include <string>
#include <vector>

#include "swan/analysis/lti.hpp"

namespace swan {

struct LoopReport {
  std::string name;           ///< e.g. "drive1_servo"
  std::string broken_at;      ///< the signal where the loop is cut, e.g. "drive1 amplifier voltage"
  std::string construction;   ///< how the plant part was obtained
  double sample_time_s{0.0};  ///< 0 for a continuous loop
  int delay_samples{0};       ///< computation delay in the loop [samples]
  LoopMargins margins;
  StateSpace loop;  ///< the open loop L (unit negative feedback) these margins are of
};

/// margins.json: {"loops": [ {name, broken_at, construction, sample_time_s, delay_samples,
/// closed_loop_stable, gain_margin_db, gain_margin_rad_s, lower_gain_margin_db, lower_gain_margin_rad_s,
/// phase_margin_deg, delay_margin_s, delay_margin_samples, crossover_rad_s, crossover_hz, absent}, ...]}.
/// A margin without a crossing is left out and its key listed in `absent` (no output holds null).
std::string MarginsJsonText(const std::vector<LoopReport>& reports);

}  // namespace swan

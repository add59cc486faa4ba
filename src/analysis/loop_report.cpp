// margins.json of a list of analysed loops (analysis.md §4).
#include "swan/analysis/loop_report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace swan {
namespace {

/// A finite number, or null for an absent margin (JSON has no infinity).
nlohmann::json NumberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

std::string MarginsJsonText(const std::vector<LoopReport>& reports) {
  nlohmann::json loops = nlohmann::json::array();
  for (const LoopReport& r : reports) {
    const LoopMargins& m = r.margins;
    loops.push_back({{"name", r.name},
                     {"broken_at", r.broken_at},
                     {"construction", r.construction},
                     {"sample_time_s", r.sample_time_s},
                     {"delay_samples", r.delay_samples},
                     {"gain_margin_db", NumberOrNull(m.gain_margin_db)},
                     {"gain_margin_rad_s", NumberOrNull(m.gain_margin_freq)},
                     {"lower_gain_margin_db", NumberOrNull(m.lower_gain_margin_db)},
                     {"phase_margin_deg", NumberOrNull(m.phase_margin_deg)},
                     {"delay_margin_s", NumberOrNull(m.delay_margin_s)},
                     {"delay_margin_samples", NumberOrNull(m.delay_margin_samples)},
                     {"crossover_rad_s", NumberOrNull(m.crossover_rad_s)},
                     {"crossover_hz", NumberOrNull(m.crossover_hz())},
                     {"closed_loop_stable", m.closed_loop_stable}});
  }
  return nlohmann::json{{"loops", loops}}.dump(2) + "\n";
}

}  // namespace swan

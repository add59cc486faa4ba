// margins.json of a list of analysed loops (analysis.md §4).
#include "swan/analysis/loop_report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace swan {
namespace {

/// Puts `key: x` into `entry` when x is finite; an absent margin (no crossing) is left out and
/// named in `absent`, since no output holds null or a non-finite number (reliability.md).
void PutMargin(nlohmann::json& entry, nlohmann::json& absent, const char* key, double x) {
  if (std::isfinite(x)) {
    entry[key] = x;
  } else {
    absent.push_back(key);
  }
}

}  // namespace

std::string MarginsJsonText(const std::vector<LoopReport>& reports) {
  nlohmann::json loops = nlohmann::json::array();
  for (const LoopReport& r : reports) {
    const LoopMargins& m = r.margins;
    nlohmann::json e = {{"name", r.name},
                        {"broken_at", r.broken_at},
                        {"construction", r.construction},
                        {"sample_time_s", r.sample_time_s},
                        {"delay_samples", r.delay_samples},
                        {"closed_loop_stable", m.closed_loop_stable}};
    nlohmann::json absent = nlohmann::json::array();
    PutMargin(e, absent, "gain_margin_db", m.gain_margin_db);
    PutMargin(e, absent, "gain_margin_rad_s", m.gain_margin_freq);
    PutMargin(e, absent, "lower_gain_margin_db", m.lower_gain_margin_db);
    PutMargin(e, absent, "lower_gain_margin_rad_s", m.lower_gain_margin_freq);
    PutMargin(e, absent, "phase_margin_deg", m.phase_margin_deg);
    PutMargin(e, absent, "delay_margin_s", m.delay_margin_s);
    PutMargin(e, absent, "delay_margin_samples", m.delay_margin_samples);
    PutMargin(e, absent, "crossover_rad_s", m.crossover_rad_s);
    PutMargin(e, absent, "crossover_hz", m.crossover_hz());
    e["absent"] = absent;
    loops.push_back(e);
  }
  return nlohmann::json{{"loops", loops}}.dump(2) + "\n";
}

}  // namespace swan

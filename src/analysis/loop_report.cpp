// margins.json of a list of analysed loops (analysis.md §4).
#include "swan/analysis/loop_report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "margins_json_internal.hpp"

namespace swan {
namespace analysis_internal {

nlohmann::json MarginsJson(const LoopMargins& m) {
  nlohmann::json e = {{"closed_loop_stable", m.closed_loop_stable}};
  nlohmann::json absent = nlohmann::json::array();
  const auto put = [&](const char* key, double x) {
    if (std::isfinite(x)) {
      e[key] = x;
    } else {
      absent.push_back(key);
    }
  };
  put("gain_margin_db", m.gain_margin_db);
  put("gain_margin_rad_s", m.gain_margin_freq);
  put("lower_gain_margin_db", m.lower_gain_margin_db);
  put("lower_gain_margin_rad_s", m.lower_gain_margin_freq);
  put("phase_margin_deg", m.phase_margin_deg);
  put("delay_margin_s", m.delay_margin_s);
  put("delay_margin_samples", m.delay_margin_samples);
  put("crossover_rad_s", m.crossover_rad_s);
  put("crossover_hz", m.crossover_hz());
  e["absent"] = absent;
  return e;
}

}  // namespace analysis_internal

std::string MarginsJsonText(const std::vector<LoopReport>& reports) {
  nlohmann::json loops = nlohmann::json::array();
  for (const LoopReport& r : reports) {
    nlohmann::json e = analysis_internal::MarginsJson(r.margins);
    e.update({{"name", r.name},
              {"broken_at", r.broken_at},
              {"construction", r.construction},
              {"sample_time_s", r.sample_time_s},
              {"delay_samples", r.delay_samples}});
    loops.push_back(e);
  }
  return nlohmann::json{{"loops", loops}}.dump(2) + "\n";
}

}  // namespace swan

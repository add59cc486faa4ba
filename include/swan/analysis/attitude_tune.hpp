#pragma once
/// Gain design of the attitude blocks against margin targets (docs/analysis.md §9, math.md §12.6):
/// t1, t2 and k_y of the heading and of the pitch block (t_f and the thrust schedule kept) chosen
/// so that at every speed of a schedule the loop that AttitudeLoopReports evaluates (level trim,
/// linearised vehicle, the schedule factor at the trim thrust, the one-sample delay) meets the
/// targets. Derivative-free: the pole placement of docs/guidance.md §2.3 (the scenario's gains)
/// as the start, a coarse scan, then Nelder–Mead in log(t1, t2, k_y).
#include <string>
#include <vector>

#include "swan/analysis/lti.hpp"
#include "swan/control/attitude.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

struct TuneTargets {
  double pm_min_deg{45.0};     ///< phase margin at every speed [deg]
  double gm_min_db{6.0};       ///< gain margin at every speed [dB]
  double dm_min_samples{2.0};  ///< delay margin at every speed [samples]
  double crossover_min{0.8};   ///< gain crossover at the nominal speed [rad/s]
  double nominal_speed{1.0};   ///< speed of the bandwidth target [m/s] (must be in the schedule)
  /// Integral gain K_y at least this fraction of the scenario's (0: free): margins alone would
  /// buy phase with a softer loop that no longer holds a heading at low thrust (docs/analysis.md §9).
  double integral_min_ratio{1.0};
};

/// The margins of one axis at one speed (the loop with the one-sample delay).
struct TunedSpeed {
  double speed{0.0};
  LoopMargins before;  ///< with the scenario's gains
  LoopMargins after;   ///< with the tuned gains
};

struct AxisTuneResult {
  std::string axis;  ///< "heading" or "pitch"
  AttitudeBlockParams gains;
  std::vector<TunedSpeed> speeds;
  bool pm_met{false}, gm_met{false}, dm_met{false}, stable_met{false}, crossover_met{false};
  std::vector<std::string> unmet;  ///< one line per unmet target: speed, margin, best value found
  int evaluations{0};
  bool met() const { return unmet.empty(); }
};

struct AttitudeTuneResult {
  TuneTargets targets;
  AttitudeParams tuned;  ///< the scenario's attitude parameters with the tuned block gains
  AxisTuneResult heading, pitch;
  std::vector<std::string> refused;  ///< speeds without a level trim (the tuning is then refused)
  bool met() const { return refused.empty() && heading.met() && pitch.met(); }
};

/// Tunes both blocks for `model` at `speeds` [m/s]. A speed without a level trim is listed in
/// `refused` and nothing is tuned.
AttitudeTuneResult TuneAttitude(const ScenarioModel& model, const TuneTargets& targets,
                                const std::vector<double>& speeds);

/// The YAML fragment `controller: attitude: heading: {t1, t2, k_y, t_f}, pitch: {...}` of `a`.
std::string TunedGainsYaml(const AttitudeParams& a);
/// `--set` overrides of the same keys ("controller.attitude.heading.t1=...").
std::vector<std::string> TunedGainsOverrides(const AttitudeParams& a);
/// tune.json: targets, gains, per-speed margins before and after, met per target and unmet lines.
std::string TuneJsonText(const AttitudeTuneResult& r);

}  // namespace swan

#pragma once
/// Gain design of the attitude blocks against margin targets (docs/analysis.md §9, math.md §12.6):
/// first the thrust schedule's cap, fitted so the slowest speed keeps the design point's loop
/// gain; then, only for a block whose gains still miss a target, t1, t2 and k_y (t_f kept) chosen
/// so that at every speed the loop that AttitudeLoopReports evaluates (level trim, linearised
/// vehicle, the schedule factor at the trim thrust, the one-sample delay) meets the targets.
/// Derivative-free: the scenario's gains (the pole placement of docs/guidance.md §2.3) as the
/// start, a coarse scan, then Nelder–Mead in log(t1, t2, k_y).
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
  /// Fit the schedule's cap (schedule_max) so that the slowest speed of the schedule gets the loop
  /// gain of the schedule's design thrust (docs/analysis.md §9); false: the scenario's cap is kept.
  bool fit_schedule{true};
  /// Bandwidth floor at every speed: the gain crossover at least this fraction of the one the
  /// scenario's gains and schedule give at that speed (0: off). Margins bought with a slower loop
  /// cost the tracking the Monte Carlo studies need (docs/analysis.md §9.1).
  double crossover_keep{0.9};
};

/// The margins of one axis at one speed (the loop with the one-sample delay).
struct TunedSpeed {
  double speed{0.0};
  double factor_before{1.0};  ///< schedule factor at the trim thrust, the scenario's cap
  double factor_after{1.0};   ///< the same with the tuned cap
  LoopMargins before;         ///< with the scenario's gains
  LoopMargins after;          ///< with the tuned gains
};

struct AxisTuneResult {
  std::string axis;  ///< "heading" or "pitch"
  AttitudeBlockParams gains;
  std::vector<TunedSpeed> speeds;
  bool pm_met{false}, gm_met{false}, dm_met{false}, stable_met{false}, crossover_met{false};
  std::vector<std::string> unmet;  ///< one line per unmet target: speed, margin, best value found
  int evaluations{0};
  bool kept{false};  ///< the scenario's gains met every target with the tuned schedule and were kept
  bool met() const { return unmet.empty(); }
};

struct AttitudeTuneResult {
  TuneTargets targets;
  AttitudeParams tuned;             ///< the scenario's attitude parameters with the tuned block gains and cap
  double schedule_max_before{0.0};  ///< the scenario's schedule_max (tuned.schedule_max is the result)
  AxisTuneResult heading, pitch;
  std::vector<std::string> refused;  ///< speeds without a level trim (the tuning is then refused)
  bool met() const { return refused.empty() && heading.met() && pitch.met(); }
};

/// Tunes both blocks for `model` at `speeds` [m/s]. A speed without a level trim is listed in
/// `refused` and nothing is tuned.
AttitudeTuneResult TuneAttitude(const ScenarioModel& model, const TuneTargets& targets,
                                const std::vector<double>& speeds);

/// The YAML fragment `controller: attitude: {heading: {t1, t2, k_y, t_f}, pitch: {...}, schedule_max}` of `a`.
std::string TunedGainsYaml(const AttitudeParams& a);
/// `--set` overrides of the same keys ("controller.attitude.heading.t1=...", "...schedule_max=...").
std::vector<std::string> TunedGainsOverrides(const AttitudeParams& a);
/// tune.json: targets, gains, per-speed margins before and after, met per target and unmet lines.
std::string TuneJsonText(const AttitudeTuneResult& r);

}  // namespace swan

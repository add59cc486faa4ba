#pragma once
/// Gain design of the drive servo against margin targets (docs/analysis.md §9.2, math.md §12.8):
/// the proportional gain k_y and the derivative time t_d of StepServo's PID (t_i and t_f kept) are
/// chosen so that the loop ServoLoopReports evaluates (the plant's drive step linearised while
/// slipping, sampled at the servo period, broken at the amplifier voltage, with the one-sample
/// computation delay) meets the targets. The scenario's gains are kept when they already do.
/// Derivative-free: a scan of factors around the scenario's gains, then a compass search in
/// log(k_y, t_d).
#include <string>
#include <vector>

#include "swan/analysis/lti.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

struct ServoTuneTargets {
  double pm_min_deg{45.0};     ///< phase margin [deg]
  double gm_min_db{6.0};       ///< gain margin [dB]
  double dm_min_samples{2.0};  ///< delay margin beyond the one-sample delay [servo samples]
  /// Bandwidth floor: the gain crossover at least this fraction of the scenario's (0: off).
  double crossover_keep{0.9};
};

/// One drive's loop (with the one-sample delay) with the scenario's gains and the tuned ones.
struct ServoDriveMargins {
  std::string name;  ///< the LoopReport name, "drive1_servo_delay1" ...
  LoopMargins before, after;
};

struct ServoTuneResult {
  ServoTuneTargets targets;
  ServoParams before;           ///< the scenario's servo parameters
  ServoParams tuned;            ///< the same with the chosen k_y and t_d
  double crossover_floor{0.0};  ///< [rad/s], 0 = none
  std::vector<ServoDriveMargins> drives;
  std::vector<std::string> unmet;  ///< one line per unmet target and drive, with the best value found
  int evaluations{0};
  bool kept{false};  ///< the scenario's gains met every target and were kept
  bool met() const { return unmet.empty(); }
};

/// Tunes the servo gains of `model`'s drives.
ServoTuneResult TuneServo(const ScenarioModel& model, const ServoTuneTargets& targets);

/// The YAML lines `  servo: {k_y: .., t_d: .., t_i: ..}` (under `controller:`) of `p`.
std::string TunedServoYaml(const ServoParams& p);
/// `--set` overrides of the same keys ("controller.servo.k_y=..." ...).
std::vector<std::string> TunedServoOverrides(const ServoParams& p);
/// `tune_json` (TuneJsonText) with a "servo" section: targets, gains before and after, the margins
/// of every drive before and after, met, unmet, kept; its "overrides" extended with the servo's.
std::string AddServoToTuneJson(const std::string& tune_json, const ServoTuneResult& r);

}  // namespace swan

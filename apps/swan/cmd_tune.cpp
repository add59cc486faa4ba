// `swan tune SCENARIO --out DIR [--speeds ...] [--pm 45] [--gm 6] [--dm 2] [--wc 0.8] [--wc-keep 0.9] [--ki-min 1]
// [--schedule fit|keep] [--servo [--servo-pm 45] [--servo-gm 6] [--servo-dm 2] [--servo-wc-keep 0.9]]
// [--set key=value ...]`: attitude gains (and with --servo the drive servo's k_y, t_d) designed against margin targets
// (docs/analysis.md §9), written to DIR/tuned_gains.yaml and DIR/tune.json. Bad input: exit 2, nothing written. Targets
// not met: both files are still written, the reasons go to stderr, exit 1.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swan/analysis/attitude_tune.hpp"
#include "swan/analysis/option_ranges.hpp"
#include "swan/analysis/servo_tune.hpp"
#include "swan/io/output.hpp"
#include "swan/io/run_output.hpp"
#include "swan/sim/scenario.hpp"

namespace swan::cli {
namespace {

struct TuneOptions {
  std::string scenario;
  std::string out_dir{"out"};
  std::vector<std::string> overrides;
  std::vector<double> speeds{0.3, 1.0, 2.0};
  TuneTargets targets;
  std::string schedule{"fit"};  ///< --schedule: fit | keep (TuneTargets::fit_schedule)
  bool servo{false};            ///< --servo: the drive servo's gains too
  ServoTuneTargets servo_targets;
};

void WriteTuneOutputs(const AttitudeTuneResult& r, const ServoTuneResult* servo, const std::filesystem::path& dir) {
  OutputDir out(dir);
  std::string yaml = TunedGainsYaml(r.tuned), json = TuneJsonText(r);
  if (servo != nullptr) {
    yaml += TunedServoYaml(servo->tuned);
    json = AddServoToTuneJson(json, *servo);
  }
  WriteTextFile(out.PathOf("tuned_gains.yaml"), yaml);
  WriteTextFile(out.PathOf("tune.json"), json);
  out.Commit();
}

/// 0 when every servo target holds, 1 (with the reasons on stderr) when one does not.
int ReportServo(const ServoTuneResult& r) {
  std::printf("servo: k_y %.6g -> %.6g V/rad, t_d %.6g -> %.6g s, t_i %.6g s%s\n", r.before.k_y, r.tuned.k_y,
              r.before.t_d, r.tuned.t_d, r.tuned.t_i, r.kept ? " (the scenario's: every target met)" : "");
  for (const ServoDriveMargins& d : r.drives) {
    std::printf("  %-19s PM %6.2f -> %6.2f deg  GM %6.2f -> %6.2f dB  DM %6.2f -> %6.2f samples  wc %6.1f -> %6.1f\n",
                d.name.c_str(), d.before.phase_margin_deg, d.after.phase_margin_deg, d.before.gain_margin_db,
                d.after.gain_margin_db, d.before.delay_margin_samples, d.after.delay_margin_samples,
                d.before.crossover_rad_s, d.after.crossover_rad_s);
  }
  for (const std::string& why : r.unmet) std::cerr << "swan: servo target not met: " << why << "\n";
  return r.met() ? 0 : 1;
}

void PrintAxis(const AxisTuneResult& a) {
  std::printf("%s: t1 %.6g, t2 %.6g, k_y %.6g, t_f %.6g%s\n", a.axis.c_str(), a.gains.t1, a.gains.t2, a.gains.k_y,
              a.gains.t_f, a.kept ? " (the scenario's: every target met with the schedule)" : "");
  for (const TunedSpeed& s : a.speeds) {
    std::printf(
        "  U %-5.3g PM %7.2f -> %7.2f deg  GM %6.2f -> %6.2f dB  DM %7.2f -> %7.2f samples  wc %5.2f -> %5.2f\n",
        s.speed, s.before.phase_margin_deg, s.after.phase_margin_deg, s.before.gain_margin_db, s.after.gain_margin_db,
        s.before.delay_margin_samples, s.after.delay_margin_samples, s.before.crossover_rad_s, s.after.crossover_rad_s);
  }
}

/// 0 when every target holds, 1 (with the reasons on stderr) when one does not.
int Report(const AttitudeTuneResult& r, const std::string& dir) {
  std::printf("schedule_max %.6g -> %.6g (schedule_thrust %.6g N)\n", r.schedule_max_before, r.tuned.schedule_max,
              r.tuned.schedule_thrust);
  PrintAxis(r.heading);
  PrintAxis(r.pitch);
  std::printf("tuned gains in %s/tuned_gains.yaml, margins in %s/tune.json\n", dir.c_str(), dir.c_str());
  for (const std::string& why : r.heading.unmet) std::cerr << "swan: target not met: " << why << "\n";
  for (const std::string& why : r.pitch.unmet) std::cerr << "swan: target not met: " << why << "\n";
  return r.met() ? 0 : 1;
}

void AddTargetOptions(CLI::App* cmd, TuneOptions& o) {
  cmd->add_option("--pm", o.targets.pm_min_deg, "phase margin target at every speed [deg]")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kPhaseMarginDeg.lo, analysis_options::kPhaseMarginDeg.hi));
  cmd->add_option("--gm", o.targets.gm_min_db, "gain margin target at every speed [dB]")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kGainMarginDb.lo, analysis_options::kGainMarginDb.hi));
  cmd->add_option("--dm", o.targets.dm_min_samples, "delay margin target at every speed [samples]")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kDelayMarginSamples.lo, analysis_options::kDelayMarginSamples.hi));
  cmd->add_option("--wc", o.targets.crossover_min, "least gain crossover at the nominal speed [rad/s]")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kCrossover.lo, analysis_options::kCrossover.hi));
  cmd->add_option("--ki-min", o.targets.integral_min_ratio,
                  "least integral gain K_y as a fraction of the scenario's (0: free)")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kIntegralMinRatio.lo, analysis_options::kIntegralMinRatio.hi));
  cmd->add_option("--wc-keep", o.targets.crossover_keep,
                  "bandwidth floor: the crossover at every speed at least this fraction of the scenario's (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kCrossoverKeep.lo, analysis_options::kCrossoverKeep.hi));
  cmd->add_option("--schedule", o.schedule,
                  "fit: the schedule's cap gives the slowest speed the design thrust's loop gain; keep: the scenario's")
      ->capture_default_str()
      ->check(CLI::IsMember({"fit", "keep"}));
  cmd->add_option("--nominal", o.targets.nominal_speed, "speed of the crossover target, one of --speeds [m/s]")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kSpeed.lo, analysis_options::kSpeed.hi));
}

void AddServoOptions(CLI::App* cmd, TuneOptions& o) {
  cmd->add_flag("--servo", o.servo, "also design the drive servo's k_y and t_d (controller.servo)");
  ServoTuneTargets& t = o.servo_targets;
  cmd->add_option("--servo-pm", t.pm_min_deg, "servo phase margin target [deg] (with --servo)")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kPhaseMarginDeg.lo, analysis_options::kPhaseMarginDeg.hi));
  cmd->add_option("--servo-gm", t.gm_min_db, "servo gain margin target [dB] (with --servo)")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kGainMarginDb.lo, analysis_options::kGainMarginDb.hi));
  cmd->add_option("--servo-dm", t.dm_min_samples, "servo delay margin target [servo samples] (with --servo)")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kDelayMarginSamples.lo, analysis_options::kDelayMarginSamples.hi));
  cmd->add_option("--servo-wc-keep", t.crossover_keep,
                  "servo bandwidth floor: the crossover at least this fraction of the scenario's (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kCrossoverKeep.lo, analysis_options::kCrossoverKeep.hi));
}

}  // namespace

void AddTuneCommand(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<TuneOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Attitude gains designed against margin targets; writes DIR/tuned_gains.yaml and DIR/tune.json");
  cmd->add_option("scenario", opts->scenario, "scenario YAML file, or preset:NAME for a built-in preset")->required();
  cmd->add_option("--out", opts->out_dir, "output directory (replaced whole if it holds a previous SWAN output)")
      ->capture_default_str();
  cmd->add_option("--set", opts->overrides, "override a key: --set controller.attitude.heading.t_f=0.05 (repeatable)");
  cmd->add_option("--speeds", opts->speeds, "speeds through the water of the schedule's level trims [m/s]")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kSpeed.lo, analysis_options::kSpeed.hi));
  AddTargetOptions(cmd, *opts);
  AddServoOptions(cmd, *opts);
  cmd->callback([opts, &exit_code]() {
    bool nominal_listed = false;
    for (const double s : opts->speeds) nominal_listed = nominal_listed || s == opts->targets.nominal_speed;
    if (!nominal_listed) {
      std::cerr << "swan: --nominal " << opts->targets.nominal_speed << " is not one of --speeds\n";
      exit_code = 2;
      return;
    }
    opts->targets.fit_schedule = opts->schedule == "fit";
    ScenarioModel model;
    if (!LoadAndBuild(opts->scenario, opts->overrides, model)) {
      exit_code = 2;
      return;
    }
    try {
      const AttitudeTuneResult r = TuneAttitude(model, opts->targets, opts->speeds);
      if (!r.refused.empty()) {
        for (const std::string& why : r.refused) std::cerr << "swan: tune: " << why << "\n";
        exit_code = 2;
        return;
      }
      ServoTuneResult servo;
      if (opts->servo) servo = TuneServo(model, opts->servo_targets);
      WriteTuneOutputs(r, opts->servo ? &servo : nullptr, opts->out_dir);
      exit_code = Report(r, opts->out_dir);
      if (opts->servo) exit_code = std::max(exit_code, ReportServo(servo));
    } catch (const IoError& e) {
      std::cerr << "swan: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace swan::cli

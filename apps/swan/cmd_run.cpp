// `swan run SCENARIO [--out DIR] [--set key=value ...]` and `swan validate SCENARIO`; SCENARIO is
// a YAML file or `preset:NAME` (a built-in preset, as in Python and sweep specs).
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swan/common/error.hpp"
#include "swan/io/output.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan::cli {
namespace {

struct RunOptions {
  std::string scenario;
  std::string out_dir{"out"};
  std::vector<std::string> overrides;
};

constexpr std::string_view kPresetPrefix = "preset:";

/// A one-line progress bar on stderr, only when stderr is a terminal. The run's own callbacks
/// stop short of 100 %; Finish() draws 100 % and ends the line, so what follows starts on its own.
class ProgressBar {
 public:
  ProgressBar() : shown_(::isatty(STDERR_FILENO) != 0) {}

  /// The callback for RunOutputOptions::progress (empty when stderr is not a terminal). It
  /// refers to this bar, which must outlive the run.
  ProgressFn Callback() {
    if (!shown_) return {};
    return [this](double f) { Draw(std::min(99, static_cast<int>(f * 100.0))); };
  }

  void Finish() {
    if (!shown_ || finished_) return;
    Draw(100);
    std::fputc('\n', stderr);
    finished_ = true;
  }

 private:
  void Draw(int pct) {
    if (pct == last_) return;
    last_ = pct;
    const int filled = pct / 5;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%", filled, "####################", 20 - filled, "", pct);
    std::fflush(stderr);
  }

  bool shown_;
  bool finished_{false};
  int last_{-1};
};

void PrintResult(const RunResult& r, const std::string& out_dir) {
  std::printf("status: %s\n", std::string(ToString(r.status)).c_str());
  if (!r.message.empty()) std::printf("message: %s\n", r.message.c_str());
  for (const Metric& m : r.metrics) {
    std::printf("  %-26s %14.6g %s\n", std::string(m.name).c_str(), m.value, std::string(m.unit).c_str());
  }
  for (const std::string& c : r.failed_criteria) std::printf("criterion not met: %s\n", c.c_str());
  std::printf("simulated %.3f s in %.3f s wall (%.0fx real time); outputs in %s\n", r.sim_time, r.wall_time,
              r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0, out_dir.c_str());
}

}  // namespace

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal) { g_stop_signal = signal; }

void CatchStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// Loads and validates a scenario; prints every violation and returns false on bad input.
bool LoadAndBuild(const std::string& path, const std::vector<std::string>& overrides, ScenarioModel& model) {
  try {
    if (path.starts_with(kPresetPrefix)) {
      const std::string name = path.substr(kPresetPrefix.size());
      const Preset* preset = FindPreset(name);
      if (preset == nullptr) {
        std::cerr << "swan: " << path << ": no built-in preset of that name; one of:";
        for (const Preset& p : PaperPresets()) std::cerr << ' ' << p.name;
        std::cerr << "\n";
        return false;
      }
      model = LoadAndBuildScenarioText(std::string(preset->yaml), path, overrides);
    } else {
      model = LoadAndBuildScenario(path, overrides);
    }
    return true;
  } catch (const ConfigError& e) {
    std::cerr << e.what() << "\n";
    std::cerr << "swan: " << e.violations().size() << " problem(s) in " << path << "; nothing was run or written\n";
    return false;
  }
}

namespace {

/// The two arguments every scenario command takes, the scenario and its --set overrides, with
/// the command's own options (`between`) listed between them in the help.
template <class Between>
void AddScenarioArguments(CLI::App* cmd, RunOptions& opts, const char* scenario_help, const char* set_help,
                          Between between) {
  cmd->add_option("scenario", opts.scenario, scenario_help)->required();
  between();
  cmd->add_option("--set", opts.overrides, set_help);
}

/// LoadAndBuild of the command's scenario; on bad input the exit code is 2.
bool LoadForCommand(const RunOptions& opts, ScenarioModel& model, int& exit_code) {
  if (LoadAndBuild(opts.scenario, opts.overrides, model)) return true;
  exit_code = 2;
  return false;
}

}  // namespace

void AddRunCommands(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* run =
      app.add_subcommand("run", "Run a scenario and write telemetry.csv, summary.json, scenario.resolved.yaml");
  AddScenarioArguments(run, *opts, "scenario YAML file, or preset:NAME for a built-in preset",
                       "override a key: --set vehicle.mass=85 (repeatable)", [&] {
                         run->add_option("--out", opts->out_dir,
                                         "output directory (replaced whole if it holds a previous run)")
                             ->capture_default_str();
                       });
  run->callback([opts, &exit_code]() {
    ScenarioModel model;
    if (!LoadForCommand(*opts, model, exit_code)) return;
    ProgressBar bar;
    try {
      RunOutputOptions o;
      o.scenario_file = opts->scenario;
      o.progress = bar.Callback();
      o.interrupt = &g_stop_signal;
      CatchStopSignals();
      const RunResult r = RunToDirectory(model, opts->out_dir, o);
      bar.Finish();
      PrintResult(r, opts->out_dir);
      exit_code = RunSucceeded(r) ? 0 : 1;
    } catch (const RunInterrupted& e) {
      std::cerr << "swan: " << e.what()
                << (e.committed() ? "; the output was already complete in " + opts->out_dir
                                  : std::string("; nothing was written"))
                << "\n";
      exit_code = 128 + e.signal();
    } catch (const IoError& e) {
      bar.Finish();
      std::cerr << "swan: " << e.what() << "\n";
      exit_code = 2;
    }
  });

  CLI::App* keys = app.add_subcommand(
      "scenario-keys", "Print the reference of every scenario key (Markdown table, as in docs/scenario.md)");
  auto shared_ranges = std::make_shared<bool>(false);
  keys->add_flag("--ranges", *shared_ranges, "print the table of the shared physical ranges instead");
  keys->callback([&exit_code, shared_ranges]() {
    std::fputs((*shared_ranges ? ScenarioRangeReference() : ScenarioKeyReference()).c_str(), stdout);
    exit_code = 0;
  });

  auto vopts = std::make_shared<RunOptions>();
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file strictly without running it");
  AddScenarioArguments(validate, *vopts, "scenario YAML file, or preset:NAME", "override a key (as for run)", [] {});
  validate->callback([vopts, &exit_code]() {
    ScenarioModel model;
    if (!LoadForCommand(*vopts, model, exit_code)) return;
    std::printf("%s: valid (%s, %.6g s)\n", vopts->scenario.c_str(), model.params.name.c_str(),
                model.params.simulation.scheduler.duration);
    exit_code = 0;
  });
}

}  // namespace swan::cli

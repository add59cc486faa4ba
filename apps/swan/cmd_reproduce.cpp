// `swan reproduce [--out DIR]`: every experiment of the paper from the built-in presets, each
// claim of the paper next to SWAN's measured value, reproduction.json, and the HTML report.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/error.hpp"
#include "swan/io/output.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"

namespace swan::cli {
namespace {

/// An experiment of the paper and the figure it answers. An experiment that goes beyond the
/// paper runs a preset with overrides (`preset`, `overrides`; a preset of its own name otherwise).
struct Experiment {
  const char* name;
  const char* figure;
  const char* preset{nullptr};
  const char* overrides{nullptr};  ///< one `key=value`, or null
};

constexpr Experiment kExperiments[] = {
    {"fig4_sine_comp", "fig4"},
    {"fig4_sine_nocomp", "fig4"},
    {"fig4_lowgain_comp", "fig4"},
    {"fig4_lowgain_nocomp", "fig4"},
    {"fig4_sweep_5deg_1hz", "fig4"},
    {"fig4_sweep_20deg_0p25hz", "fig4"},
    {"wobble_duct", "wobble"},
    {"wobble_noduct", "wobble"},
    {"duct_spin_tilt", "wobble"},
    {"fig8_dock_free", "fig8"},
    {"fig8_dock_plus90", "fig8"},
    {"fig8_dock_minus90", "fig8"},
    {"fig11_path", "fig11"},
    // Beyond the paper: Fig. 11's path flown through the navigation filter on navigation-grade
    // sensors instead of the true state (docs/navigation.md, docs/sensors.md).
    {"fig11_path_mems_nav", "fig11", "fig11_path", "sensors.profile=mems_nav"},
};

struct ExperimentRun {
  bool ran{false};
  std::string error;  // why it could not run
  ScenarioModel model;
  RunResult result;
};

double MetricOf(const ExperimentRun& e, std::string_view name) {
  for (const Metric& m : e.result.metrics) {
    if (m.name == name) return m.value;
  }
  return std::nan("");
}

struct Claim {
  std::string id, experiment, text, unit, comparison;
  double paper{0.0};      ///< the reference value (reproduction.json "paper"); what it is: `reference`
  std::string reference;  ///< where the reference value comes from: the paper, a closed form, SWAN's bound
  double measured{std::nan("")};
  bool pass{false};
};

// The claims, each comparing a measured metric with a reference value and saying what that value
// is: a number the paper prints, a closed form, or SWAN's own bound where the paper states a
// behaviour without a number.
constexpr const char* kPaperFig4 = "paper: Fig. 4 bound";
constexpr const char* kPaperFig11 = "paper: Fig. 11 bound";
constexpr const char* kSwanDock = "SWAN's bound: the paper shows the docking, prints no number";

/// The claims as they are made, on the runs they are made from.
struct ClaimList {
  const std::map<std::string, ExperimentRun>& runs;
  std::vector<Claim> claims;

  const ExperimentRun* Run(const std::string& name) const {
    auto it = runs.find(name);
    return it != runs.end() && it->second.ran ? &it->second : nullptr;
  }

  /// |metric| <= bound. A claim on a mission's final state counts only when the mission reported
  /// completion; other claims only need a run that did not break down (diverged, FK lost,
  /// wall-clock limit).
  void AtMost(std::string id, const std::string& exp, std::string text, const std::string& metric, double bound,
              std::string unit, std::string reference, bool needs_completion = false) {
    Claim c{std::move(id), exp, std::move(text), std::move(unit), "<=", bound, std::move(reference)};
    if (const ExperimentRun* e = Run(exp)) {
      const RunStatus st = e->result.status;
      const bool run_ok =
          needs_completion ? st == RunStatus::kCompleted : (st == RunStatus::kCompleted || st == RunStatus::kTimeUp);
      c.measured = std::abs(MetricOf(*e, metric));
      c.pass = c.measured <= bound && run_ok;
      if (!run_ok) c.comparison = "<= (run " + std::string(ToString(st)) + ")";
    }
    claims.push_back(c);
  }
};

void AddFig4Claims(ClaimList& l) {
  l.AtMost("fig4_axis_error_with_compensation", "fig4_sine_comp",
           "Fig. 4 curve 2: with dry-friction compensation the thrust-axis error never exceeds 0.5 deg "
           "(10 deg, 0.5 Hz sine)",
           "axis_error_max_deg", 0.5, "deg", kPaperFig4);
  l.AtMost("fig4_sweep_5deg_1hz", "fig4_sweep_5deg_1hz",
           "Fig. 4 sweep point: 5 deg at 1 Hz, with compensation, error <= 0.5 deg", "axis_error_max_deg", 0.5, "deg",
           "paper's Fig. 4 bound, at an amplitude and frequency the paper does not give");
  l.AtMost("fig4_sweep_20deg_0p25hz", "fig4_sweep_20deg_0p25hz",
           "Fig. 4 sweep point: 20 deg at 0.25 Hz, with compensation, error <= 0.5 deg", "axis_error_max_deg", 0.5,
           "deg", "paper's Fig. 4 bound, at an amplitude and frequency the paper does not give");
  Claim c{"fig4_compensation_reduces_error",
          "fig4_lowgain_nocomp",
          "Fig. 4 curve 1 above curve 2: without compensation the error is clearly larger "
          "(shown at amplifier gain K_y = 50 V/rad); measured = error ratio without/with",
          "-",
          ">",
          1.5,
          "SWAN's threshold for \"clearly\": the paper draws curve 1 above curve 2, prints no ratio"};
  const ExperimentRun* a = l.Run("fig4_lowgain_nocomp");
  const ExperimentRun* b = l.Run("fig4_lowgain_comp");
  if (a != nullptr && b != nullptr) {
    c.measured = MetricOf(*a, "axis_error_max_deg") / MetricOf(*b, "axis_error_max_deg");
    c.pass = c.measured > c.paper;  // "clearly": at least 1.5 times larger
  }
  l.claims.push_back(c);
}

void AddRollClaims(ClaimList& l) {
  l.AtMost("wobble_free_roll", "wobble_duct",
           "Wobble-free: with the finned duct loop the steady |roll| at full thrust stays <= 0.5 deg",
           "roll_steady_max_abs_deg", 0.5, "deg", "SWAN's bound: the paper says \"wobble-free\", prints no number");
  Claim c{"wobble_without_duct",
          "wobble_noduct",
          "Without duct rotation the hull rolls until W*Y_c*sin(roll) = Q_T (closed form; within 5 %)",
          "deg",
          "~",
          0.0,
          "closed form asin(Q_T / (W Y_c)) from the scenario: the paper prints no number"};
  if (const ExperimentRun* e = l.Run("wobble_noduct")) {
    const ScenarioParams& p = e->model.params;
    const double thrust = p.controller.open_loop.thrust1;
    const double q_t = thrust * p.propeller.diameter * p.propeller.k_q / p.propeller.k_t;
    const double w_yc = e->model.plant.weight() * p.vehicle.metacentric_height;
    c.paper = RadToDeg(std::asin(q_t / w_yc));
    c.measured = std::abs(MetricOf(*e, "roll_steady_mean_deg"));
    c.pass = std::abs(c.measured - c.paper) <= 0.05 * c.paper;
  }
  l.claims.push_back(c);
  l.AtMost("duct_spin_at_tilt", "duct_spin_tilt",
           "Duct spinning at full thrust with the thrust axis held at 20 deg tilt: error within the Fig. 4 bound",
           "axis_error_max_deg", 0.5, "deg", "paper's Fig. 4 bound, applied to a spinning duct at 20 deg tilt");
}

void AddDockingClaims(ClaimList& l) {
  struct Dock {
    const char* exp;
    const char* mode;
    bool heading;
  };
  for (const Dock d : {Dock{"fig8_dock_free", "mode 1 (no docking constraint)", false},
                       Dock{"fig8_dock_plus90", "mode 2 (phi0 = +pi/2)", true},
                       Dock{"fig8_dock_minus90", "mode 3 (phi0 = -pi/2)", true}}) {
    const std::string e = d.exp;
    l.AtMost(e + "_position", e, std::string("Figs. 8/10 ") + d.mode + ": arrives within 0.5 m of P0",
             "dock_position_error_m", 0.5, "m", kSwanDock, true);
    l.AtMost(e + "_speed", e, std::string("Figs. 8/10 ") + d.mode + ": stops (speed <= 0.05 m/s)",
             "dock_final_speed_mps", 0.05, "m/s", kSwanDock, true);
    if (d.heading) {
      l.AtMost(e + "_heading", e, std::string("Figs. 8/10 ") + d.mode + ": final heading error <= 3 deg",
               "dock_heading_error_deg", 3.0, "deg", kSwanDock, true);
    }
  }
}

void AddPathClaims(ClaimList& l) {
  l.AtMost("fig11_path_deviation", "fig11_path",
           "Fig. 11: along the 3-D path at 1 m/s (X0 component) the deviation never exceeds 0.8 m", "cross_track_max_m",
           0.8, "m", kPaperFig11, true);
  // The true deviation is at most the deviation the controller saw plus its largest position
  // error, so the bound is checked on that sum.
  Claim c{"fig11_path_deviation_mems_nav",
          "fig11_path_mems_nav",
          "Beyond the paper: Fig. 11's path flown on navigation-grade sensors through the navigation "
          "filter stays within 0.8 m (measured = estimated deviation + largest position error)",
          "m",
          "<=",
          0.8,
          "paper's Fig. 11 bound, on sensors the paper does not fly"};
  if (const ExperimentRun* e = l.Run("fig11_path_mems_nav")) {
    c.measured = MetricOf(*e, "cross_track_max_m") + MetricOf(*e, "nav_position_error_max_m");
    c.pass = c.measured <= 0.8 && e->result.status == RunStatus::kCompleted;
  }
  l.claims.push_back(c);
}

/// Builds the list of claims from the runs.
std::vector<Claim> EvaluateClaims(const std::map<std::string, ExperimentRun>& runs) {
  ClaimList l{runs, {}};
  AddFig4Claims(l);
  AddRollClaims(l);
  AddDockingClaims(l);
  AddPathClaims(l);
  return std::move(l.claims);
}

std::string PythonPath() {
  if (const char* env = std::getenv("SWAN_PYTHONPATH")) return env;
#ifdef SWAN_BUILD_PYTHON_DIR
  if (std::filesystem::exists(std::filesystem::path(SWAN_BUILD_PYTHON_DIR) / "swan")) return SWAN_BUILD_PYTHON_DIR;
#endif
  return "";
}

/// Runs `python3 -m MODULE ARG` with the package on PYTHONPATH; returns the exit status.
int RunPython(const std::string& module, const std::string& arg) {
  const std::string pp = PythonPath();
  std::string cmd;
  if (!pp.empty()) cmd += "PYTHONPATH='" + pp + "'${PYTHONPATH:+:$PYTHONPATH} ";
  cmd += "/usr/bin/python3 -m " + module + " '" + arg + "'";
  return std::system(cmd.c_str());
}

/// Test hook (tests/cli/signals_cli_test.cpp): with SWAN_TEST_HOLD_AFTER_EXPERIMENTS=N in the
/// environment, the worker that finishes the N-th experiment waits there until a stop signal
/// arrives, so a test can signal a reproduction at a known point without timing it. 0: no hold.
long HoldAfterExperiments() {
  const char* v = std::getenv("SWAN_TEST_HOLD_AFTER_EXPERIMENTS");
  return v != nullptr ? std::strtol(v, nullptr, 10) : 0;
}

struct ReproduceOptions {
  std::string out_dir{"swan-reproduction"};
  std::vector<std::string> only;
  bool report{true};
  int jobs{0};
};

/// The experiments --only asks for (all without it); false (with a message) on an unknown name.
bool SelectExperiments(const std::vector<std::string>& only, std::vector<const Experiment*>& todo) {
  for (const Experiment& e : kExperiments) {
    bool wanted = only.empty();
    for (const std::string& n : only) wanted = wanted || n == e.name;
    if (wanted) todo.push_back(&e);
  }
  for (const std::string& n : only) {
    bool known = false;
    for (const Experiment& e : kExperiments) known = known || n == e.name;
    if (!known) {
      std::cerr << "swan reproduce: --only " << n << ": unknown experiment; one of:";
      for (const Experiment& e : kExperiments) std::cerr << ' ' << e.name;
      std::cerr << "\n";
      return false;
    }
  }
  return true;
}

/// Builds the model of every experiment before anything runs; false (with the report) when one
/// is not valid.
bool LoadExperiments(const std::vector<const Experiment*>& todo, std::map<std::string, ExperimentRun>& runs) {
  for (const Experiment* e : todo) {
    ExperimentRun& r = runs[e->name];
    const Preset* preset = FindPreset(e->preset != nullptr ? e->preset : e->name);
    if (preset == nullptr) {
      r.error = "no built-in preset";
      continue;
    }
    try {
      std::vector<std::string> overrides;
      if (e->overrides != nullptr) overrides.emplace_back(e->overrides);
      r.model = LoadAndBuildScenarioText(std::string(preset->yaml), "preset " + std::string(e->name), overrides);
    } catch (const ConfigError& err) {
      std::cerr << err.what() << "\n";
      return false;
    }
  }
  return true;
}

/// Runs the experiments into `out`, `jobs` at a time (0: all cores), until done or stopped by a
/// signal. The experiments are independent: results do not depend on the order.
void RunExperiments(const std::vector<const Experiment*>& todo, std::map<std::string, ExperimentRun>& runs,
                    OutputDir& out, int jobs_asked) {
  const long hold_after = HoldAfterExperiments();
  std::atomic<std::size_t> next{0};
  std::atomic<long> finished{0};
  auto worker = [&]() {
    for (std::size_t k = next++; k < todo.size() && g_stop_signal == 0; k = next++) {
      ExperimentRun& r = runs[todo[k]->name];
      if (!r.error.empty()) continue;
      try {
        RunOutputOptions ro;
        ro.scenario_file = std::string("preset:") + todo[k]->name;
        ro.interrupt = &g_stop_signal;
        r.result = RunToDirectory(r.model, out.PathOf(todo[k]->name), ro);
        r.ran = true;
      } catch (const RunInterrupted&) {
        break;  // its own temporary directory is gone; the whole output goes below
      } catch (const std::exception& ex) {
        r.error = ex.what();
      }
      if (++finished == hold_after) {
        while (g_stop_signal == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned jobs = jobs_asked > 0 ? static_cast<unsigned>(jobs_asked) : hw;
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < std::min<unsigned>(jobs, static_cast<unsigned>(todo.size())); ++j) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
}

/// reproduction.json: the claims of the selected experiments and what each experiment ended with.
nlohmann::ordered_json ReproductionJson(const std::vector<Claim>& claims, const std::vector<const Experiment*>& todo,
                                        std::map<std::string, ExperimentRun>& runs) {
  nlohmann::ordered_json j;
  j["claims"] = nlohmann::ordered_json::array();
  bool all_pass = true;
  for (const Claim& c : claims) {
    if (runs.find(c.experiment) == runs.end()) continue;  // not selected with --only
    all_pass = all_pass && c.pass;
    nlohmann::ordered_json jc{{"id", c.id},
                              {"experiment", c.experiment},
                              {"claim", c.text},
                              {"paper", c.paper},
                              {"reference", c.reference},
                              {"unit", c.unit},
                              {"comparison", c.comparison},
                              {"pass", c.pass}};
    if (std::isfinite(c.measured)) jc["measured"] = c.measured;  // absent when not measured: never null
    j["claims"].push_back(jc);
  }
  j["experiments"] = nlohmann::ordered_json::array();
  for (const Experiment* e : todo) {
    const ExperimentRun& r = runs[e->name];
    nlohmann::ordered_json je{{"name", e->name}, {"dir", e->name}, {"figure", e->figure}};
    je["status"] = r.ran ? std::string(ToString(r.result.status)) : std::string("not_run");
    if (!r.error.empty()) je["error"] = r.error;
    if (r.ran) {
      je["wall_time_s"] = r.result.wall_time;
      je["sim_time_s"] = r.result.sim_time;
    }
    j["experiments"].push_back(je);
  }
  j["success"] = all_pass;
  return j;
}

/// The table of claims on stdout, and the experiments that could not run.
void PrintClaims(const std::vector<Claim>& claims, const std::map<std::string, ExperimentRun>& runs,
                 const std::string& out_dir) {
  std::printf("%-44s %10s %10s %-6s %s\n", "claim", "reference", "SWAN", "unit", "result");
  for (const Claim& c : claims) {
    if (runs.find(c.experiment) == runs.end()) continue;
    std::printf("%-44s %10.4g %10.4g %-6s %s\n", c.id.c_str(), c.paper, c.measured, c.unit.c_str(),
                c.pass ? "pass" : "FAIL");
  }
  for (const auto& [name, r] : runs) {
    if (!r.error.empty()) std::printf("experiment %s not run: %s\n", name.c_str(), r.error.c_str());
  }
  std::printf("outputs in %s (reproduction.json)\n", out_dir.c_str());
}

/// The exit code of a command stopped by a signal before it wrote anything.
int Interrupted() {
  std::cerr << "swan reproduce: interrupted by signal " << g_stop_signal << "; nothing was written\n";
  return 128 + g_stop_signal;
}

void Reproduce(const ReproduceOptions& o, int& exit_code) {
  std::vector<const Experiment*> todo;
  std::map<std::string, ExperimentRun> runs;
  if (!SelectExperiments(o.only, todo) || !LoadExperiments(todo, runs)) {
    exit_code = 2;
    return;
  }

  // From here on SIGINT and SIGTERM stop the command at its next check (docs/reliability.md).
  CatchStopSignals();
  try {
    OutputDir out(o.out_dir);
    RunExperiments(todo, runs, out, o.jobs);
    if (g_stop_signal != 0) {  // `out` is not committed: its destructor removes the temporary tree
      exit_code = Interrupted();
      return;
    }

    const std::vector<Claim> claims = EvaluateClaims(runs);
    const nlohmann::ordered_json j = ReproductionJson(claims, todo, runs);
    {
      std::ofstream f(out.PathOf("reproduction.json"));
      f << j.dump(2) << "\n";
      if (!f) throw IoError("cannot write reproduction.json");
    }
    if (g_stop_signal != 0) {
      exit_code = Interrupted();
      return;
    }
    out.Commit();

    PrintClaims(claims, runs, o.out_dir);
    if (o.report) {
      if (RunPython("swan.report", o.out_dir) == 0) {
        std::printf("report: %s/report.html\n", o.out_dir.c_str());
      } else {
        std::fprintf(stderr, "swan reproduce: the Python report could not be made (python3 -m swan.report)\n");
      }
    }
    exit_code = j["success"].get<bool>() ? 0 : 1;
    if (g_stop_signal != 0) {  // during the report: the runs and reproduction.json are in place
      std::cerr << "swan reproduce: interrupted by signal " << g_stop_signal << "; the output was already complete in "
                << o.out_dir << "\n";
      exit_code = 128 + g_stop_signal;
    }
  } catch (const IoError& e) {
    std::cerr << "swan reproduce: " << e.what() << "\n";
    exit_code = 2;
  }
}

}  // namespace

void AddReproduceCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Run every experiment of the paper from built-in presets and compare with its claims");
  cmd->add_option("--out", o->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--only", o->only, "run only these experiments (repeatable)");
  cmd->add_flag("!--no-report", o->report, "skip the Python plots and HTML report");
  cmd->add_option("--jobs", o->jobs, "experiments run in parallel (default: all cores)")->check(CLI::Range(1, 64));
  cmd->callback([o, &exit_code]() { Reproduce(*o, exit_code); });

  auto run_dir = std::make_shared<std::string>();
  CLI::App* plot = app.add_subcommand(
      "plot",
      "Standard panel of one run, and its navigation figure when it flew on the filter (python3 -m swan.plot RUN_DIR)");
  plot->add_option("run_dir", *run_dir, "output directory of swan run")->required()->check(CLI::ExistingDirectory);
  plot->callback([run_dir, &exit_code]() { exit_code = RunPython("swan.plot", *run_dir) == 0 ? 0 : 1; });
}

}  // namespace swan::cli

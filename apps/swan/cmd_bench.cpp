// `swan bench [--mission NAME ...] [--repeat N] [--json FILE] [--accuracy]`: whole-mission speed of
// the paper's missions at their own fidelity (no telemetry written), and optionally their
// agreement with a run at 10x smaller plant steps (docs/performance.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "swan/common/error.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/accuracy.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan::cli {
namespace {

/// A 120 s open-loop run at default fidelity: the plant and the servo loops without guidance.
constexpr const char* kOpenLoopName = "open_loop_120s";
constexpr const char* kOpenLoopYaml =
    "name: open_loop_120s\nmission: {type: open_loop}\nsimulation: {duration: 120}\n"
    "controller: {open_loop: {prop_mode: thrust, thrust0: 50, thrust1: 50, delta_r_deg: 5}}\n";

const std::vector<std::string> kDefaultMissions = {kOpenLoopName,    "fig4_sine_comp",   "wobble_duct",
                                                   "fig8_dock_free", "fig8_dock_plus90", "fig8_dock_minus90",
                                                   "fig11_path"};

struct BenchOptions {
  std::vector<std::string> missions;
  std::vector<std::string> overrides;
  int repeat{5};
  int factor{10};
  bool accuracy{false};
  std::string json_path;
};

struct Stats {
  double median{0.0}, min{0.0}, max{0.0};
};

Stats Summarise(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  const double med = n % 2 == 1 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  return {med, x.front(), x.back()};
}

nlohmann::ordered_json ToJson(const Stats& s) { return {{"median", s.median}, {"min", s.min}, {"max", s.max}}; }

/// A preset name, the built-in open-loop run, or a scenario file.
ScenarioModel LoadMission(const std::string& name, const std::vector<std::string>& overrides) {
  if (name == kOpenLoopName) return LoadAndBuildScenarioText(kOpenLoopYaml, name, overrides);
  if (const Preset* p = FindPreset(name)) return LoadAndBuildScenarioText(std::string(p->yaml), name, overrides);
  return LoadAndBuildScenario(name, overrides);
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

double LoadAverage() {
  std::ifstream in("/proc/loadavg");
  double one = -1.0;
  in >> one;
  return one;
}

/// Loads every mission before anything runs: a bad name is bad input (message, false).
bool LoadModels(const std::vector<std::string>& names, const std::vector<std::string>& overrides,
                std::vector<ScenarioModel>& models) {
  for (const std::string& n : names) {
    if (n != kOpenLoopName && FindPreset(n) == nullptr && !std::filesystem::is_regular_file(n)) {
      std::cerr << "swan bench: --mission " << n
                << ": not a preset, not open_loop_120s and not a scenario file (presets:";
      for (const Preset& p : PaperPresets()) std::cerr << " " << p.name;
      std::cerr << ")\n";
      return false;
    }
    try {
      models.push_back(LoadMission(n, overrides));
    } catch (const ConfigError& e) {
      std::cerr << e.what() << "\nswan bench: " << n << " is not a valid scenario; nothing was run\n";
      return false;
    }
  }
  return true;
}

/// The --accuracy comparison of `last` with a run at o.factor times smaller plant steps, printed
/// where it differs; `ok` is cleared when any metric does.
nlohmann::ordered_json AccuracyJson(const ScenarioModel& m, const RunResult& last, const BenchOptions& o, bool& ok) {
  const AccuracyReport rep = CompareWithRefined(m, last, o.factor);
  ok = ok && rep.ok;
  nlohmann::ordered_json ja{{"factor", o.factor},
                            {"ok", rep.ok},
                            {"status", std::string(ToString(rep.run.status))},
                            {"reference_status", std::string(ToString(rep.reference.status))},
                            {"metrics", nlohmann::ordered_json::array()}};
  for (const MetricAgreement& a : rep.metrics) {
    ja["metrics"].push_back({{"name", a.name},
                             {"unit", a.unit},
                             {"value", a.value},
                             {"reference", a.reference},
                             {"allowed", a.allowed},
                             {"ok", a.ok}});
    if (!a.ok) {
      std::printf("    accuracy: %-26s %12.6g vs %12.6g at dt/%d (allowed +-%.3g %s)\n", a.name.c_str(), a.value,
                  a.reference, o.factor, a.allowed, a.unit.c_str());
    }
  }
  std::printf("    accuracy vs dt/%d: %s (%zu metrics)\n", o.factor, rep.ok ? "all agree" : "DIFFERS",
              rep.metrics.size());
  return ja;
}

/// o.repeat runs of one mission: its line of the table and its entry of the JSON.
nlohmann::ordered_json BenchMission(const ScenarioModel& m, const std::string& name, const BenchOptions& o, bool& ok) {
  std::vector<double> wall, rtf, steps, ticks;
  RunResult last;
  for (int r = 0; r < o.repeat; ++r) {
    last = RunScenario(m, nullptr);
    const double w = std::max(last.wall_time, 1e-9);
    wall.push_back(w);
    rtf.push_back(last.sim_time / w);
    steps.push_back(static_cast<double>(last.plant_steps) / w);
    ticks.push_back(static_cast<double>(last.servo_ticks + last.vehicle_ticks) / w);
  }
  const Stats sw = Summarise(wall), sr = Summarise(rtf), sp = Summarise(steps), st = Summarise(ticks);
  const std::string status(ToString(last.status));
  std::printf("%-20s %9.2f %10s %8.1f (%5.1f-%6.1f) %8.0fx (%5.0f-%5.0f) %13.3gM %13.3gM\n", name.c_str(),
              last.sim_time, status.c_str(), 1e3 * sw.median, 1e3 * sw.min, 1e3 * sw.max, sr.median, sr.min, sr.max,
              sp.median / 1e6, st.median / 1e6);
  nlohmann::ordered_json jm{{"name", name},
                            {"status", status},
                            {"sim_time_s", last.sim_time},
                            {"plant_steps", last.plant_steps},
                            {"servo_ticks", last.servo_ticks},
                            {"vehicle_ticks", last.vehicle_ticks},
                            {"wall_time_s", ToJson(sw)},
                            {"real_time_factor", ToJson(sr)},
                            {"plant_steps_per_s", ToJson(sp)},
                            {"controller_ticks_per_s", ToJson(st)}};
  if (o.accuracy) jm["accuracy"] = AccuracyJson(m, last, o, ok);
  return jm;
}

/// Writes the JSON results to `path` ('-': stdout); false (with a message) when it cannot.
bool WriteJson(const nlohmann::ordered_json& j, const std::string& path) {
  const std::string text = j.dump(2) + "\n";
  if (path == "-") {
    std::fputs(text.c_str(), stdout);
    return true;
  }
  std::ofstream f(path);
  f << text;
  if (!f) {
    std::cerr << "swan bench: cannot write " << path << "\n";
    return false;
  }
  return true;
}

int RunBench(const BenchOptions& o) {
  const std::vector<std::string>& names = o.missions.empty() ? kDefaultMissions : o.missions;
  std::vector<ScenarioModel> models;
  if (!LoadModels(names, o.overrides, models)) return 2;

  nlohmann::ordered_json j;
  j["machine"] = {{"cpu", CpuModel()},
                  {"hardware_threads", std::thread::hardware_concurrency()},
                  {"load_average_1min_at_start", LoadAverage()},
                  {"compiler", __VERSION__}};
  j["repeat"] = o.repeat;
  j["overrides"] = o.overrides;
  j["missions"] = nlohmann::ordered_json::array();

  std::printf("%-20s %9s %10s %20s %22s %14s %14s\n", "mission", "sim [s]", "status", "wall [ms] med (min-max)",
              "real-time factor", "plant steps/s", "ctrl ticks/s");
  bool all_ok = true;
  for (std::size_t i = 0; i < models.size(); ++i) j["missions"].push_back(BenchMission(models[i], names[i], o, all_ok));
  std::printf("machine: %s, %u hardware threads, load average %.2f at start; one core per run\n", CpuModel().c_str(),
              std::thread::hardware_concurrency(), LoadAverage());

  if (!o.json_path.empty() && !WriteJson(j, o.json_path)) return 2;
  return all_ok ? 0 : 1;
}

}  // namespace

void AddBenchCommand(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Whole-mission speed: wall time, real-time factor, plant steps/s and controller ticks/s");
  cmd->add_option("--mission", opt->missions,
                  "preset name, open_loop_120s or scenario file (repeatable; default: the paper missions)");
  cmd->add_option("--set", opt->overrides, "key.path=value override applied to every mission (repeatable)");
  cmd->add_option("--repeat", opt->repeat, "runs per mission (median, min, max over them)")->check(CLI::Range(1, 1000));
  cmd->add_option("--json", opt->json_path, "also write the results as JSON to this file ('-' = stdout)");
  cmd->add_flag("--accuracy", opt->accuracy,
                "also compare every metric with a run at --factor times smaller plant steps (exit 1 if any differs)");
  cmd->add_option("--factor", opt->factor, "plant-step refinement of the --accuracy reference")
      ->check(CLI::Range(2, 1000));
  cmd->callback([opt, &exit_code] { exit_code = RunBench(*opt); });
}

}  // namespace swan::cli

// `swan margins SCENARIO --out DIR [--speeds ...] [--wrist lag|servo-loop] [--set key=value ...]`: stability margins of
// the scenario's loops at its parameters, written to DIR/margins.json (docs/analysis.md). On bad input: exit 2, every
// violation on stderr, nothing written.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swan/analysis/all_loops.hpp"
#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/option_ranges.hpp"
#include "swan/io/output.hpp"
#include "swan/io/run_output.hpp"
#include "swan/sim/scenario.hpp"

namespace swan::cli {
namespace {

struct MarginsOptions {
  std::string scenario;
  std::string out_dir{"out"};
  std::vector<std::string> overrides;
  std::vector<double> speeds{0.3, 1.0, 2.0};  // attitude loops: level trims at these speeds [m/s]
  std::string wrist{kWristLag};               // attitude loops' wrist: kWristLag | kWristServoLoop
};

/// DIR/margins.json, written atomically (the directory appears whole or not at all).
void WriteMarginsJson(const std::vector<LoopReport>& reports, const std::filesystem::path& dir) {
  OutputDir out(dir);
  WriteTextFile(out.PathOf("margins.json"), MarginsJsonText(reports));
  out.Commit();
}

std::string Db(double x) {
  if (!std::isfinite(x)) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f dB", x);
  return buf;
}

void PrintReports(const std::vector<LoopReport>& reports, const std::string& dir) {
  for (const LoopReport& r : reports) {
    const LoopMargins& m = r.margins;
    std::printf("%-22s GM %-10s PM %7.2f deg at %8.2f rad/s  delay margin %.4g s%s\n", r.name.c_str(),
                Db(m.gain_margin_db).c_str(), m.phase_margin_deg, m.crossover_rad_s, m.delay_margin_s,
                m.closed_loop_stable ? "" : "  CLOSED LOOP UNSTABLE");
  }
  std::printf("margins in %s/margins.json\n", dir.c_str());
}

}  // namespace

void AddMarginsCommand(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<MarginsOptions>();
  CLI::App* cmd = app.add_subcommand("margins", "Stability margins of the scenario's loops; writes DIR/margins.json");
  cmd->add_option("scenario", opts->scenario, "scenario YAML file, or preset:NAME for a built-in preset")->required();
  cmd->add_option("--out", opts->out_dir, "output directory (replaced whole if it holds a previous SWAN output)")
      ->capture_default_str();
  cmd->add_option("--set", opts->overrides, "override a key: --set controller.servo.k_y=200 (repeatable)");
  cmd->add_option("--speeds", opts->speeds, "speeds through the water of the attitude loops' level trims [m/s]")
      ->capture_default_str()
      ->check(CLI::Range(analysis_options::kSpeed.lo, analysis_options::kSpeed.hi));
  cmd->add_option("--wrist", opts->wrist,
                  "the wrist in the heading and pitch loops: lag (a 30 ms first-order lag) or servo-loop (the drive "
                  "servo's linearised closed loop)")
      ->capture_default_str()
      ->check(CLI::IsMember({kWristLag, kWristServoLoop}));
  cmd->callback([opts, &exit_code]() {
    ScenarioModel model;
    if (!LoadAndBuild(opts->scenario, opts->overrides, model)) {
      exit_code = 2;
      return;
    }
    try {
      const LoopReports all = AllLoopReports(model, opts->speeds, WristModelFromName(opts->wrist));
      for (const std::string& why : all.refused) std::cerr << "swan: attitude loops: " << why << "\n";
      const std::vector<LoopReport>& reports = all.loops;
      WriteMarginsJson(reports, opts->out_dir);
      PrintReports(reports, opts->out_dir);
      exit_code = 0;
    } catch (const IoError& e) {
      std::cerr << "swan: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace swan::cli

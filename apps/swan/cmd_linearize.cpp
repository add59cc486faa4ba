// `swan linearize SCENARIO --speed U [--climb DEG] [--branch low|high] [--out DIR] [--set k=v ...]`:
// the trim of steady straight flight of the scenario's plant, the linearisation about it and its
// modes, written to DIR/linearization.json (docs/linearization.md §7).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swan/analysis/linearization_report.hpp"
#include "swan/analysis/option_ranges.hpp"
#include "swan/common/angles.hpp"
#include "swan/io/output.hpp"
#include "swan/io/run_output.hpp"
#include "swan/sim/scenario.hpp"

namespace swan::cli {
namespace {

struct LinearizeOptions {
  std::string scenario;
  std::string out_dir{"out"};
  std::vector<std::string> overrides;
  double speed{1.0};
  double climb_deg{0.0};
  std::string branch{"low"};
};

}  // namespace

void AddLinearizeCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "linearize", "Trim steady straight flight and linearise the vehicle about it (DIR/linearization.json)");
  cmd->add_option("scenario", o->scenario, "scenario YAML file, or preset:NAME")->required();
  cmd->add_option("--speed", o->speed, "speed through the water U [m/s]")
      ->required()
      ->check(CLI::Range(analysis_options::kSpeed.lo, analysis_options::kSpeed.hi));
  cmd->add_option("--climb", o->climb_deg, "flight-path angle, > 0 climbing [deg]")
      ->check(CLI::Range(analysis_options::kClimbDeg.lo, analysis_options::kClimbDeg.hi))
      ->capture_default_str();
  cmd->add_option("--branch", o->branch, "equilibrium: low (alpha = 0 when level) or high (math.md §7.1)")
      ->check(CLI::IsMember({"low", "high"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--set", o->overrides, "override a key (as for run)");
  cmd->callback([o, &exit_code]() {
    ScenarioModel model;
    if (!LoadAndBuild(o->scenario, o->overrides, model)) {
      exit_code = 2;
      return;
    }
    const LinearizationReport r =
        BuildLinearization(model, {o->speed, o->climb_deg, o->branch == "high" ? TrimBranch::kHigh : TrimBranch::kLow});
    const TrimResult& t = r.trim;
    if (!t.ok) {
      std::cerr << "swan: no trim: " << t.reason << "; nothing was written\n";
      exit_code = 1;
      return;
    }
    try {
      // DIR appears whole or not at all (OutputDir), as for every other command.
      OutputDir out(o->out_dir);
      WriteTextFile(out.PathOf("linearization.json"), LinearizationJsonText(r, o->scenario));
      out.Commit();
    } catch (const IoError& e) {
      std::cerr << "swan: " << e.what() << "\n";
      exit_code = 2;
      return;
    }
    std::printf(
        "trim at %.6g m/s, climb %.6g deg: pitch %.6g deg, alpha %.6g deg, delta_d %.6g deg, n %.6g rev/s, "
        "T %.6g N; wrote %s/linearization.json\n",
        o->speed, o->climb_deg, RadToDeg(t.pitch), RadToDeg(t.angle_of_attack), RadToDeg(t.delta_d), t.prop_speed,
        t.thrust, o->out_dir.c_str());
    exit_code = 0;
  });
}

}  // namespace swan::cli

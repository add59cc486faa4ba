// `swan linearize SCENARIO --speed U [--climb DEG] [--branch low|high] [--out DIR] [--set k=v ...]`:
// the trim of steady straight flight of the scenario's plant, the linearisation about it and its
// modes, written to DIR/linearization.json (docs/linearization.md §7).
// `swan linearize SCENARIO --hover [--current CX,CY,CZ] [--heading DEG | --into-current] ...`: the
// same about the hover at rest over the ground in a current (docs/linearization.md §8).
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
  bool hover{false};
  std::vector<double> current;  ///< empty: the scenario's environment.current
  double heading_deg{0.0};
  bool into_current{false};
};

// DIR appears whole or not at all (OutputDir), as for every other command.
bool WriteJson(const std::string& out_dir, const std::string& text, int& exit_code) {
  try {
    OutputDir out(out_dir);
    WriteTextFile(out.PathOf("linearization.json"), text);
    out.Commit();
  } catch (const IoError& e) {
    std::cerr << "swan: " << e.what() << "\n";
    exit_code = 2;
    return false;
  }
  return true;
}

void RunStraight(const LinearizeOptions& o, const ScenarioModel& model, int& exit_code) {
  const LinearizationReport r =
      BuildLinearization(model, {o.speed, o.climb_deg, o.branch == "high" ? TrimBranch::kHigh : TrimBranch::kLow});
  const TrimResult& t = r.trim;
  if (!t.ok) {
    std::cerr << "swan: no trim: " << t.reason << "; nothing was written\n";
    exit_code = 1;
    return;
  }
  if (!WriteJson(o.out_dir, LinearizationJsonText(r, o.scenario), exit_code)) return;
  std::printf(
      "trim at %.6g m/s, climb %.6g deg: pitch %.6g deg, alpha %.6g deg, delta_d %.6g deg, n %.6g rev/s, "
      "T %.6g N; wrote %s/linearization.json\n",
      o.speed, o.climb_deg, RadToDeg(t.pitch), RadToDeg(t.angle_of_attack), RadToDeg(t.delta_d), t.prop_speed, t.thrust,
      o.out_dir.c_str());
  exit_code = 0;
}

void RunHover(const LinearizeOptions& o, const ScenarioModel& model, int& exit_code) {
  const Eigen::Vector3d given =
      o.current.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(o.current[0], o.current[1], o.current[2]);
  const HoverTrimRequest q =
      HoverRequestFor(model, o.current.empty() ? nullptr : &given, o.heading_deg, o.into_current);
  const HoverLinearizationReport r = BuildHoverLinearization(model, q);
  const HoverTrimResult& t = r.trim;
  if (!t.ok) {
    std::cerr << "swan: no hover trim: " << t.reason << "; nothing was written\n";
    exit_code = 1;
    return;
  }
  if (!WriteJson(o.out_dir, HoverLinearizationJsonText(r, o.scenario), exit_code)) return;
  std::printf(
      "hover in current (%.6g, %.6g, %.6g) m/s at heading %.6g deg: pitch %.6g deg, roll %.6g deg, delta_d %.6g deg, "
      "delta_r %.6g deg, n %.6g rev/s, roll torque %.6g N m, T %.6g N; wrote %s/linearization.json\n",
      q.current_earth.x(), q.current_earth.y(), q.current_earth.z(), RadToDeg(t.heading), RadToDeg(t.pitch),
      RadToDeg(t.roll), RadToDeg(t.delta_d), RadToDeg(t.delta_r), t.prop_speed, t.roll_torque, t.thrust,
      o.out_dir.c_str());
  exit_code = 0;
}

// The straight-flight options (--speed, --climb, --branch) exclude --hover.
void AddHoverOptions(CLI::App* cmd, LinearizeOptions& o, const std::vector<CLI::Option*>& straight) {
  CLI::Option* hover =
      cmd->add_flag("--hover", o.hover, "trim at rest over the ground in a current instead (docs/linearization.md §8)");
  for (CLI::Option* s : straight) hover->excludes(s);
  cmd->add_option("--current", o.current,
                  "CX,CY,CZ water velocity in world axes, Y up [m/s] (default: the scenario's environment.current)")
      ->delimiter(',')
      ->expected(3)
      ->needs(hover)
      ->check(CLI::Range(analysis_options::kCurrent.lo, analysis_options::kCurrent.hi));
  CLI::Option* heading = cmd->add_option("--heading", o.heading_deg, "preset heading of the hover [deg]")
                             ->needs(hover)
                             ->check(CLI::Range(analysis_options::kHeadingDeg.lo, analysis_options::kHeadingDeg.hi));
  cmd->add_flag("--into-current", o.into_current, "free heading: the current from dead ahead (weathervaning)")
      ->needs(hover)
      ->excludes(heading);
}

}  // namespace

void AddLinearizeCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "linearize", "Trim steady straight flight and linearise the vehicle about it (DIR/linearization.json)");
  cmd->add_option("scenario", o->scenario, "scenario YAML file, or preset:NAME")->required();
  CLI::Option* speed = cmd->add_option("--speed", o->speed, "speed through the water U [m/s] (required unless --hover)")
                           ->check(CLI::Range(analysis_options::kSpeed.lo, analysis_options::kSpeed.hi));
  CLI::Option* climb = cmd->add_option("--climb", o->climb_deg, "flight-path angle, > 0 climbing [deg]")
                           ->check(CLI::Range(analysis_options::kClimbDeg.lo, analysis_options::kClimbDeg.hi))
                           ->capture_default_str();
  CLI::Option* branch =
      cmd->add_option("--branch", o->branch, "equilibrium: low (alpha = 0 when level) or high (math.md §7.1)")
          ->check(CLI::IsMember({"low", "high"}))
          ->capture_default_str();
  cmd->add_option("--out", o->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--set", o->overrides, "override a key (as for run)");
  AddHoverOptions(cmd, *o, {speed, climb, branch});
  cmd->callback([o, speed, &exit_code]() {
    if (!o->hover && speed->count() == 0) {
      std::cerr << "swan: linearize needs --speed U (in [" << analysis_options::kSpeed.lo << ", "
                << analysis_options::kSpeed.hi << "] m/s) or --hover\n";
      exit_code = 2;
      return;
    }
    ScenarioModel model;
    if (!LoadAndBuild(o->scenario, o->overrides, model)) {
      exit_code = 2;
      return;
    }
    if (o->hover) {
      RunHover(*o, model, exit_code);
    } else {
      RunStraight(*o, model, exit_code);
    }
  });
}

}  // namespace swan::cli

// `swan linearize SCENARIO --speed U [--climb DEG] [--branch low|high] [--out DIR] [--set k=v ...]`:
// the trim of steady straight flight of the scenario's plant, the linearisation about it and its
// modes, written to DIR/linearization.json (docs/linearization.md §7).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/trim.hpp"
#include "swan/analysis/vehicle_linear.hpp"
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

nlohmann::json MatrixJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json TrimJson(const TrimResult& t, const LinearizeOptions& o) {
  return {{"speed", o.speed},
          {"climb_deg", o.climb_deg},
          {"branch", o.branch},
          {"pitch_deg", RadToDeg(t.pitch)},
          {"angle_of_attack_deg", RadToDeg(t.angle_of_attack)},
          {"delta_d_deg", RadToDeg(t.delta_d)},
          {"prop_speed", t.prop_speed},
          {"thrust", t.thrust},
          {"residual", t.residual},
          {"iterations", t.iterations},
          {"state", std::vector<double>(t.x.data(), t.x.data() + t.x.size())},
          {"input", std::vector<double>(t.u.data(), t.u.data() + t.u.size())}};
}

nlohmann::json LoopsJson(const LinearModel& lin, const AttitudeParams& a, double thrust) {
  nlohmann::json loops;
  const double k = AttitudeScheduleFactor(a, thrust);
  loops["schedule_factor"] = k;
  for (AttitudeAxis axis : {AttitudeAxis::kHeading, AttitudeAxis::kPitch}) {
    const bool heading = axis == AttitudeAxis::kHeading;
    AttitudeBlockParams g = heading ? a.heading : a.pitch;
    g.k_y *= k;
    nlohmann::json poles = nlohmann::json::array();
    for (std::complex<double> p : Poles(DiscreteAttitudeLoop(lin, axis, g, {}))) poles.push_back({p.real(), p.imag()});
    loops[heading ? "heading" : "pitch"] = {
        {"characteristic_pure_derivative", ContinuousCharacteristic(AxisChannel(lin, axis), axis, g)},
        {"sampled_loop_poles", poles}};
  }
  return loops;
}

nlohmann::json Report(const ScenarioModel& model, const TrimResult& t, const LinearizeOptions& o) {
  StepStudy st;
  const LinearModel lin = LinearizeVehicleWithStudy(model.plant, t.x, t.u, st);
  nlohmann::json modes = nlohmann::json::array();
  for (const Mode& m : VehicleModes(lin))
    modes.push_back({{"re", m.eigenvalue.real()},
                     {"im", m.eigenvalue.imag()},
                     {"mode", m.name},
                     {"dominant_state", m.dominant_state},
                     {"share", m.share}});
  return {{"scenario", o.scenario},
          {"trim", TrimJson(t, o)},
          {"state_names", lin.state_names},
          {"input_names", lin.input_names},
          {"A", MatrixJson(lin.A)},
          {"B", MatrixJson(lin.B)},
          {"modes", modes},
          {"step_study",
           {{"steps", st.steps},
            {"change_A_half", st.change_A_half},
            {"change_A_quarter", st.change_A_quarter},
            {"change_B_half", st.change_B_half},
            {"change_B_quarter", st.change_B_quarter},
            {"max_abs_A", st.max_abs_A},
            {"max_abs_B", st.max_abs_B}}},
          {"attitude_loops", LoopsJson(lin, model.params.controller.attitude, t.thrust)}};
}

}  // namespace

void AddLinearizeCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "linearize", "Trim steady straight flight and linearise the vehicle about it (DIR/linearization.json)");
  cmd->add_option("scenario", o->scenario, "scenario YAML file, or preset:NAME")->required();
  cmd->add_option("--speed", o->speed, "speed through the water U [m/s]")->required()->check(CLI::Range(1e-3, 50.0));
  cmd->add_option("--climb", o->climb_deg, "flight-path angle, > 0 climbing [deg]")
      ->check(CLI::Range(-89.0, 89.0))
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
    const TrimRequest req{o->speed, DegToRad(o->climb_deg), o->branch == "high" ? TrimBranch::kHigh : TrimBranch::kLow};
    const TrimResult t = FindTrim(model.plant, req);
    if (!t.ok) {
      std::cerr << "swan: no trim: " << t.reason << "; nothing was written\n";
      exit_code = 1;
      return;
    }
    try {
      // DIR appears whole or not at all (OutputDir), as for every other command.
      OutputDir out(o->out_dir);
      WriteTextFile(out.PathOf("linearization.json"), Report(model, t, *o).dump(2) + "\n");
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

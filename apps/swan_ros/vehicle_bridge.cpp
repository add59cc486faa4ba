#include "vehicle_bridge.hpp"

#include <nlohmann/json.hpp>
#include <span>
#include <string_view>

#include "ros_frames.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/error.hpp"
#include "swan/io/output.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/step.hpp"
#include "swan/wrist/thrust.hpp"
#include "vehicle_command.hpp"

namespace swan::rosbridge {
namespace {

std::array<double, 3> Array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 4> Array(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace

std::string DecodeVehicleCommand(std::span<const double> data, VehicleCommand& out) {
  if (data.size() != 3 && data.size() != 4) {
    return "the command has " + std::to_string(data.size()) +
           " numbers; expected [delta_d, delta_r, prop_speed] or [delta_d, delta_r, prop_speed, duct_rate]";
  }
  VehicleCommand c;
  c.deflection.delta_d = data[0];
  c.deflection.delta_r = data[1];
  c.prop_speed = data[2];
  if (data.size() == 4) {
    c.duct = DuctCommandMode::kFixedRate;
    c.duct_rate = data[3];
  }
  out = c;
  return "";
}

struct VehicleBridge::Impl {
  std::string scenario_file;
  ScenarioParams base;
  std::unique_ptr<ScenarioModel> model;  // outlives sim
  std::unique_ptr<OutputDir> out_dir;
  std::unique_ptr<CsvWriter> csv;
  std::unique_ptr<CsvTelemetrySink> sink;
  std::unique_ptr<Simulation> sim;
  std::string goal;

  void Begin(const ScenarioParams& params, ControlLevel level) {
    model = std::make_unique<ScenarioModel>(ScenarioModel::Build(params, scenario_file));
    if (out_dir && model->params.outputs.telemetry) {
      std::vector<std::string> header(kColumnNames.begin(), kColumnNames.end());
      csv = std::make_unique<CsvWriter>(out_dir->PathOf("telemetry.csv"), std::move(header));
      sink = std::make_unique<CsvTelemetrySink>(*csv);
    }
    sim = std::make_unique<Simulation>(*model, sink.get(), level);
  }
};

VehicleBridge::VehicleBridge(const std::string& scenario_file, const std::vector<std::string>& overrides,
                             const std::string& out_dir)
    : impl_(std::make_unique<Impl>()) {
  impl_->scenario_file = scenario_file;
  try {
    impl_->base = LoadAndBuildScenario(scenario_file, overrides).params;
    if (!out_dir.empty()) impl_->out_dir = std::make_unique<OutputDir>(out_dir);
  } catch (const ConfigError& e) {
    throw BridgeInputError(std::string(e.what()) + "\n" + std::to_string(e.violations().size()) + " problem(s) in " +
                           scenario_file + "; nothing was run");
  } catch (const IoError& e) {
    throw BridgeInputError(e.what());
  }
}

VehicleBridge::~VehicleBridge() = default;

void VehicleBridge::Start(bool vehicle_level) {
  if (impl_->sim) return;
  impl_->Begin(impl_->base, vehicle_level ? ControlLevel::kVehicle : ControlLevel::kScenario);
}

std::string VehicleBridge::StartDock(const std::array<double, 3>& position_enu,
                                     const std::array<double, 4>& attitude_wxyz, std::string& description) {
  if (impl_->sim) return "the run has started";
  const Vec3 p_enu(position_enu[0], position_enu[1], position_enu[2]);
  const Quat q(attitude_wxyz[0], attitude_wxyz[1], attitude_wxyz[2], attitude_wxyz[3]);
  if (!p_enu.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-6) {
    return "the goal pose is not finite or its quaternion is zero";
  }
  ScenarioParams params = impl_->base;
  params.mission.type = MissionType::kDock;
  params.mission.dock.constrained = true;
  params.mission.dock.target = WorldFromEnu(p_enu);
  try {
    params.mission.dock.final_heading = HeadingFromEnuAttitude(q);
    // The goal passes every range a scenario file's keys pass (mission.dock.target lies in the
    // workspace, ...): loading the resolved scenario again checks them all, with the key's name.
    params = LoadScenarioText(WriteResolvedYaml(params), "goal pose", {});
    impl_->Begin(params, ControlLevel::kScenario);
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const ConfigError& e) {
    impl_->sim.reset();
    impl_->model.reset();
    return std::string("the scenario cannot fly to it: ") + e.what();
  }
  const Vec3& p = params.mission.dock.target;
  impl_->goal = "dock at (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
                ") m in {0}, final heading " + std::to_string(RadToDeg(params.mission.dock.final_heading)) + " deg";
  description = impl_->goal;
  return "";
}

bool VehicleBridge::started() const { return impl_->sim != nullptr; }

std::string VehicleBridge::SetCommand(const std::vector<double>& data) {
  if (!impl_->sim) return "the run has not started";
  if (impl_->sim->control_level() != ControlLevel::kVehicle) {
    return "the run flies SWAN's own controller; vehicle commands are not taken";
  }
  VehicleCommand c;
  std::string why = DecodeVehicleCommand(data, c);
  if (!why.empty()) return why;
  try {
    impl_->sim->SetVehicleCommand(c);
  } catch (const std::invalid_argument& e) {
    // The node says "command refused" itself: keep the reason only.
    constexpr std::string_view kPrefix = "vehicle command refused: ";
    std::string_view reason = e.what();
    if (reason.substr(0, kPrefix.size()) == kPrefix) reason.remove_prefix(kPrefix.size());
    return std::string(reason);
  }
  return "";
}

void VehicleBridge::Step() { impl_->sim->Step(); }
bool VehicleBridge::done() const { return impl_->sim->done(); }
double VehicleBridge::time() const { return impl_->sim ? impl_->sim->time() : 0.0; }

PeriodOutput VehicleBridge::Output() const {
  const Simulation& sim = *impl_->sim;
  PeriodOutput o;
  o.t = sim.time();
  const PlantState& s = sim.state();
  o.truth_position = Array(EnuFromWorld(s.p_0G));
  o.truth_attitude = Array(EnuAttitude(s.q_0b));
  o.truth_velocity = Array(FluFromBody(s.v_b));
  o.truth_rate = Array(FluFromBody(s.w_b));

  // What the controller sees: the navigation solution (the truth with the ideal profile).
  const NavigationState& e = sim.estimate();
  o.estimate_position = Array(EnuFromWorld(e.p_0G));
  o.estimate_attitude = Array(EnuAttitudeFromEuler(e.heading, e.pitch, e.roll));
  o.estimate_velocity = Array(FluFromBody(e.v_b));
  o.estimate_rate = Array(FluFromBody(e.w_b));
  o.sigma_position = Array(EnuFromWorld(e.sigma_p).cwiseAbs());
  o.sigma_velocity = Array(FluFromBody(e.sigma_v).cwiseAbs());
  // sigma_attitude is (heading, pitch, roll): about ENU/FLU z, y and x (math.md §1.3).
  o.sigma_rpy = {e.sigma_attitude.z(), e.sigma_attitude.y(), e.sigma_attitude.x()};

  const SensorData& drives = sim.truth();
  o.joint_angle = Array(drives.theta);
  o.joint_rate = Array(drives.theta_rate);
  o.motor_current = Array(drives.motor_current);

  // The propeller's thrust on the hull, F = T t_b at P, and its moment about G (math.md §1.4).
  const PlantOutputs& out = sim.outputs();
  const Vec3 force_b = out.thrust * out.t_b;
  o.thrust_force = Array(FluFromBody(force_b));
  o.thrust_moment = Array(FluFromBody(MomentAboutG(force_b, impl_->model->params.vehicle.thrust_arm)));
  return o;
}

std::string VehicleBridge::End(const RosReport& report, bool& success, std::string& status) {
  if (!impl_->sim) Start(false);
  const RunResult r = impl_->sim->Finish();
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(SummaryJson(*impl_->model, r, impl_->scenario_file));
  nlohmann::ordered_json ros;
  ros["end_reason"] = report.end_reason;
  ros["control"] = report.control;
  ros["lockstep"] = report.lockstep;
  ros["periods"] = report.periods;
  ros["commands_accepted"] = report.commands_accepted;
  ros["commands_rejected"] = report.commands_rejected;
  if (!report.last_rejection.empty()) ros["last_rejection"] = report.last_rejection;
  if (!impl_->goal.empty()) ros["goal"] = impl_->goal;
  summary["ros"] = ros;
  const std::string text = summary.dump(2) + "\n";
  if (impl_->out_dir) {
    if (impl_->csv) impl_->csv->Close();
    WriteTextFile(impl_->out_dir->PathOf("summary.json"), text);
    WriteTextFile(impl_->out_dir->PathOf("scenario.resolved.yaml"), WriteResolvedYaml(impl_->model->params));
    impl_->out_dir->Commit();
  }
  success = RunSucceeded(r);
  status = std::string(ToString(r.status));
  return text;
}

}  // namespace swan::rosbridge

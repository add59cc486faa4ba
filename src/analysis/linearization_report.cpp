// The trim, linearisation and attitude loops of `swan linearize`, and linearization.json.
#include "swan/analysis/linearization_report.hpp"

#include <nlohmann/json.hpp>

#include "swan/analysis/attitude_margins.hpp"
#include "swan/common/angles.hpp"

namespace swan {
namespace {

nlohmann::json MatrixJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json TrimJson(const TrimResult& t, const LinearizationRequest& o) {
  return {{"speed", o.speed},
          {"climb_deg", o.climb_deg},
          {"branch", o.branch == TrimBranch::kHigh ? "high" : "low"},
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

nlohmann::json LoopsJson(const LinearizationReport& r) {
  nlohmann::json loops;
  loops["schedule_factor"] = r.schedule_factor;
  for (const TrimAttitudeLoop& l : r.loops) {
    nlohmann::json poles = nlohmann::json::array();
    for (std::complex<double> p : l.sampled_poles) poles.push_back({p.real(), p.imag()});
    loops[l.axis == AttitudeAxis::kHeading ? "heading" : "pitch"] = {
        {"characteristic_pure_derivative", l.characteristic}, {"sampled_loop_poles", poles}};
  }
  return loops;
}

nlohmann::json StudyJson(const StepStudy& st) {
  return {{"steps", st.steps},
          {"change_A_half", st.change_A_half},
          {"change_A_quarter", st.change_A_quarter},
          {"change_B_half", st.change_B_half},
          {"change_B_quarter", st.change_B_quarter},
          {"max_abs_A", st.max_abs_A},
          {"max_abs_B", st.max_abs_B}};
}

nlohmann::json ModesJson(const std::vector<Mode>& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const Mode& m : modes)
    out.push_back({{"re", m.eigenvalue.real()},
                   {"im", m.eigenvalue.imag()},
                   {"mode", m.name},
                   {"dominant_state", m.dominant_state},
                   {"share", m.share}});
  return out;
}

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json HoverTrimJson(const HoverTrimResult& t, const HoverTrimRequest& q) {
  nlohmann::json free = nlohmann::json::object();
  for (std::size_t i = 0; i < kHoverFreeNames.size(); ++i) {
    free[std::string(kHoverFreeNames[i])] = t.free_values[static_cast<Eigen::Index>(i)];
  }
  return {{"kind", "hover"},
          {"current_earth", ToVector(q.current_earth)},
          {"heading_mode", q.heading_mode == HoverHeading::kIntoCurrent ? "into_current" : "preset"},
          {"heading_deg", RadToDeg(t.heading)},
          {"free_variables", std::vector<std::string>(kHoverFreeNames.begin(), kHoverFreeNames.end())},
          {"free_values", free},
          {"pitch_deg", RadToDeg(t.pitch)},
          {"roll_deg", RadToDeg(t.roll)},
          {"delta_d_deg", RadToDeg(t.delta_d)},
          {"delta_r_deg", RadToDeg(t.delta_r)},
          {"prop_speed", t.prop_speed},
          {"roll_torque", t.roll_torque},
          {"max_roll_torque", q.max_roll_torque},
          {"thrust", t.thrust},
          {"relative_velocity_body", ToVector(t.relative_velocity)},
          {"residual", t.residual},
          {"iterations", t.iterations},
          {"state", ToVector(t.x)},
          {"input", ToVector(t.u)}};
}

}  // namespace

HoverLinearizationReport BuildHoverLinearization(const ScenarioModel& model, const HoverTrimRequest& request) {
  HoverLinearizationReport r;
  r.request = request;
  r.trim = FindHoverTrim(model.plant, request);
  if (!r.trim.ok) return r;
  r.vehicle = LinearizeVehicleWithStudy(model.plant, r.trim.x, r.trim.u, r.study, 1e-6, request.current_earth);
  r.modes = VehicleModes(r.vehicle);
  return r;
}

HoverTrimRequest HoverRequestFor(const ScenarioModel& model, const Eigen::Vector3d* current, double heading_deg,
                                 bool into_current) {
  HoverTrimRequest q;
  q.current_earth = current != nullptr ? *current : Eigen::Vector3d(model.plant.environment().current);
  q.heading = DegToRad(heading_deg);
  q.heading_mode = into_current ? HoverHeading::kIntoCurrent : HoverHeading::kPreset;
  q.max_roll_torque = RollTorqueBound(model.plant, model.params.controller.tvc.duct.duct_rate_max);
  return q;
}

std::string HoverLinearizationJsonText(const HoverLinearizationReport& r, const std::string& scenario) {
  const nlohmann::json j = {{"scenario", scenario},
                            {"trim", HoverTrimJson(r.trim, r.request)},
                            {"state_names", r.vehicle.state_names},
                            {"input_names", r.vehicle.input_names},
                            {"A", MatrixJson(r.vehicle.A)},
                            {"B", MatrixJson(r.vehicle.B)},
                            {"modes", ModesJson(r.modes)},
                            {"step_study", StudyJson(r.study)}};
  return j.dump(2) + "\n";
}

LinearizationReport BuildLinearization(const ScenarioModel& model, const LinearizationRequest& request) {
  LinearizationReport r;
  r.request = request;
  r.trim = FindTrim(model.plant, {request.speed, DegToRad(request.climb_deg), request.branch});
  if (!r.trim.ok) return r;
  r.vehicle = LinearizeVehicleWithStudy(model.plant, r.trim.x, r.trim.u, r.study);
  r.modes = VehicleModes(r.vehicle);
  const AttitudeParams& a = model.params.controller.attitude;
  r.schedule_factor = AttitudeScheduleFactor(a, r.trim.thrust);
  const std::array<AttitudeAxis, 2> axes{AttitudeAxis::kHeading, AttitudeAxis::kPitch};
  for (std::size_t i = 0; i < axes.size(); ++i) {
    TrimAttitudeLoop& l = r.loops[i];
    l.axis = axes[i];
    l.gains = l.axis == AttitudeAxis::kHeading ? a.heading : a.pitch;
    l.gains.k_y *= r.schedule_factor;
    l.characteristic = ContinuousCharacteristic(AxisChannel(r.vehicle, l.axis), l.axis, l.gains);
    l.sampled_poles = Poles(DiscreteAttitudeLoop(r.vehicle, l.axis, l.gains, {}));
    l.open_loop = AttitudeOpenLoop(r.vehicle, l.axis, l.gains, {});
  }
  return r;
}

std::string LinearizationJsonText(const LinearizationReport& r, const std::string& scenario) {
  const nlohmann::json j = {{"scenario", scenario},
                            {"trim", TrimJson(r.trim, r.request)},
                            {"state_names", r.vehicle.state_names},
                            {"input_names", r.vehicle.input_names},
                            {"A", MatrixJson(r.vehicle.A)},
                            {"B", MatrixJson(r.vehicle.B)},
                            {"modes", ModesJson(r.modes)},
                            {"step_study", StudyJson(r.study)},
                            {"attitude_loops", LoopsJson(r)}};
  return j.dump(2) + "\n";
}

}  // namespace swan

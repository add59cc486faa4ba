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

}  // namespace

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
  nlohmann::json modes = nlohmann::json::array();
  for (const Mode& m : r.modes)
    modes.push_back({{"re", m.eigenvalue.real()},
                     {"im", m.eigenvalue.imag()},
                     {"mode", m.name},
                     {"dominant_state", m.dominant_state},
                     {"share", m.share}});
  const nlohmann::json j = {{"scenario", scenario},
                            {"trim", TrimJson(r.trim, r.request)},
                            {"state_names", r.vehicle.state_names},
                            {"input_names", r.vehicle.input_names},
                            {"A", MatrixJson(r.vehicle.A)},
                            {"B", MatrixJson(r.vehicle.B)},
                            {"modes", modes},
                            {"step_study", StudyJson(r.study)},
                            {"attitude_loops", LoopsJson(r)}};
  return j.dump(2) + "\n";
}

}  // namespace swan

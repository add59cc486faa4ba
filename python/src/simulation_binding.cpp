// _swan.Simulation: the step API (swan/sim/step.hpp) for Python. Each call that advances the
// simulation releases the GIL while C++ steps; states come back as dicts of floats and numpy
// arrays (copies, so they stay valid after the next step). The Python class swan.Simulation
// (python/swan/simulation.py) wraps this one and adds the Python controller callable.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "module.hpp"
#include "swan/plant/plant.hpp"
#include "swan/sim/step.hpp"

namespace swan::python {
namespace {

py::array_t<double> Array3(const Vec3& v) { return py::array_t<double>(3, v.data()); }

ControlLevel LevelFromName(const std::string& name) {
  for (const ControlLevel l : {ControlLevel::kScenario, ControlLevel::kVehicle, ControlLevel::kDrive}) {
    if (name == ToString(l)) return l;
  }
  throw std::invalid_argument("Simulation: control must be 'scenario', 'vehicle' or 'drive', not '" + name + "'");
}

/// Heading, pitch and roll [rad] of a navigation solution (or of the truth).
void PutEuler(const NavigationState& n, py::dict& d) {
  d["heading"] = n.heading;
  d["pitch"] = n.pitch;
  d["roll"] = n.roll;
}

/// The navigation-solution fields every estimate and sensor dict has.
void PutNavigation(const NavigationState& n, py::dict& d) {
  d["position"] = Array3(n.p_0G);
  d["velocity_body"] = Array3(n.v_b);
  PutEuler(n, d);
  d["rates_body"] = Array3(n.w_b);
  d["velocity_water_body"] = Array3(n.v_water_b);
  d["current"] = Array3(n.current_0);
  d["sigma_position"] = Array3(n.sigma_p);
  d["sigma_velocity"] = Array3(n.sigma_v);
  d["sigma_attitude"] = Array3(n.sigma_attitude);
  d["sigma_current"] = Array3(n.sigma_current);
  d["health"] = n.health;
}

/// One simulation of a scenario, stepped from Python. Keeps the model alive through the shared
/// pointer of the Scenario it was made from; the telemetry buffer lives as long as it does.
class PySimulation {
 public:
  PySimulation(const Scenario& s, const std::string& control, bool telemetry) : model_(s.model), file_(s.file) {
    if (telemetry && model_->params.outputs.telemetry) sink_ = std::make_unique<BufferSink>(MaxRows(*model_));
    sim_ = std::make_unique<Simulation>(*model_, sink_.get(), LevelFromName(control));
  }

  bool Step() {
    py::gil_scoped_release release;
    return sim_->Step().done;
  }
  bool StepFor(double seconds) {
    py::gil_scoped_release release;
    return sim_->StepFor(seconds).done;
  }
  /// To the end of the run (or the end of the duration) in one call.
  bool RunToEnd() {
    py::gil_scoped_release release;
    while (!sim_->done()) sim_->Step();
    return true;
  }
  void Reset(std::optional<int> seed) {
    if (sink_) sink_->clear();
    if (seed) {
      sim_->Reset(*seed);
    } else {
      sim_->Reset();
    }
  }
  py::dict Finish() {
    RunResult r;
    {
      py::gil_scoped_release release;
      r = sim_->Finish();
    }
    py::dict d = ResultDict(*model_, r, file_);
    if (sink_) d["telemetry"] = TelemetryArray(*sink_);
    return d;
  }

  void SetVehicleCommand(double delta_d, double delta_r, double prop_speed, std::optional<double> duct_rate) {
    VehicleCommand c;
    c.deflection = {delta_d, delta_r};
    c.prop_speed = prop_speed;
    if (duct_rate) {
      c.duct = DuctCommandMode::kFixedRate;
      c.duct_rate = *duct_rate;
    }
    sim_->SetVehicleCommand(c);
  }
  void SetDriveCommand(const py::array_t<double, py::array::c_style | py::array::forcecast>& voltages,
                       double prop_speed) {
    if (voltages.ndim() != 1 || voltages.shape(0) != 3) {
      throw std::invalid_argument("set_drive_command: voltages must be 3 numbers [V]");
    }
    ActuatorCommand c;
    c.motor_voltage = Vec3(voltages.at(0), voltages.at(1), voltages.at(2));
    c.prop_speed = prop_speed;
    sim_->SetDriveCommand(c);
  }

  py::dict State() const {
    const PlantState& s = sim_->state();
    const SensorData& truth = sim_->truth();
    const PlantOutputs& out = sim_->outputs();
    py::dict d;
    d["t"] = sim_->time();
    d["position"] = Array3(s.p_0G);
    d["quaternion"] =
        py::array_t<double>(4, std::array<double, 4>{s.q_0b.w(), s.q_0b.x(), s.q_0b.y(), s.q_0b.z()}.data());
    d["velocity_body"] = Array3(s.v_b);
    d["rates_body"] = Array3(s.w_b);
    PutEuler(truth, d);
    d["theta"] = Array3(s.theta);
    d["motor_speed"] = Array3(Vec3(s.motor[0].speed, s.motor[1].speed, s.motor[2].speed));
    d["motor_current"] = Array3(Vec3(s.motor[0].current, s.motor[1].current, s.motor[2].current));
    d["prop_speed"] = s.prop_speed;
    const Deflection live = ThrustDeflection(sim_->scratch());
    d["delta_d"] = live.delta_d;
    d["delta_r"] = live.delta_r;
    d["thrust"] = out.thrust;
    d["duct_rate"] = out.duct_rate;
    d["motor_voltage"] = Array3(out.motor_voltage);
    d["current"] = Array3(out.current_0);
    return d;
  }
  py::dict Sensors() const {
    const SensorData& s = sim_->sensors();
    py::dict d;
    d["t"] = s.t;
    PutNavigation(s, d);
    d["theta"] = Array3(s.theta);
    d["theta_rate"] = Array3(s.theta_rate);
    d["motor_current"] = Array3(s.motor_current);
    d["prop_speed"] = s.prop_speed;
    return d;
  }
  py::dict Estimate() const {
    py::dict d;
    d["t"] = sim_->time();
    PutNavigation(sim_->estimate(), d);
    return d;
  }
  py::dict Control() const {
    const ControlTelemetry& c = sim_->control();
    using Ref = double ControlTelemetry::*;
    static constexpr std::array<std::pair<const char*, Ref>, 8> kRefs{
        {{"heading_ref", &ControlTelemetry::heading_ref},
         {"pitch_ref", &ControlTelemetry::pitch_ref},
         {"speed_ref", &ControlTelemetry::speed_ref},
         {"thrust_ref", &ControlTelemetry::thrust_ref},
         {"delta_d_ref", &ControlTelemetry::delta_d_ref},
         {"delta_r_ref", &ControlTelemetry::delta_r_ref},
         {"duct_angle_ref", &ControlTelemetry::duct_angle_ref},
         {"duct_rate_ref", &ControlTelemetry::duct_rate_ref}}};
    py::dict d;
    for (const auto& [name, ref] : kRefs) d[name] = c.*ref;
    d["theta_ref"] = Array3(c.theta_ref);
    d["cross_track"] = c.cross_track;
    d["leg"] = c.leg;
    return d;
  }
  py::dict Command() const {
    const ActuatorCommand& c = sim_->command();
    py::dict d;
    d["motor_voltage"] = Array3(c.motor_voltage);
    d["prop_speed"] = c.prop_speed;
    return d;
  }
  py::dict Limits() const {
    const CommandLimits& l = sim_->command_limits();
    const WristParams& w = model_->wrist.params();
    py::dict d;
    d["prop_speed_forward"] = l.prop_speed_forward;
    d["prop_speed_reverse"] = l.prop_speed_reverse;
    d["duct_rate_max"] = l.duct_rate_max;
    d["voltage_max"] = l.voltage_max;
    d["tilt_limit"] = w.limit == TiltLimitKind::kCone ? "cone" : "box";
    d["tilt_max"] = w.tilt_max;
    d["delta_d_max"] = w.delta_d_max;
    d["delta_r_max"] = w.delta_r_max;
    return d;
  }

  const Simulation& sim() const { return *sim_; }
  double vehicle_period() const {
    return static_cast<double>(model_->vehicle_every) * model_->params.simulation.numerics.dt;
  }

 private:
  std::shared_ptr<const ScenarioModel> model_;
  std::string file_;
  std::unique_ptr<BufferSink> sink_;
  std::unique_ptr<Simulation> sim_;
};

}  // namespace

void BindSimulation(py::module_& mod) {
  py::class_<PySimulation>(mod, "Simulation",
                           "The closed loop of one scenario, stepped one vehicle-controller period at a time "
                           "(swan::Simulation). Advancing calls release the GIL.")
      .def(py::init<const Scenario&, const std::string&, bool>(), py::arg("scenario"), py::arg("control") = "scenario",
           py::arg("telemetry") = true,
           "control: 'scenario' (the scenario's controller), 'vehicle' (set_vehicle_command) or "
           "'drive' (set_drive_command). telemetry=False keeps no rows.")
      .def("step", &PySimulation::Step, "One vehicle period; returns True once the run has ended.")
      .def("step_for", &PySimulation::StepFor, py::arg("seconds"),
           "round(seconds / vehicle_period) periods, fewer if the run ends; returns done.")
      .def("run_to_end", &PySimulation::RunToEnd, "Steps to the end of the run in one call.")
      .def("reset", &PySimulation::Reset, py::arg("seed") = py::none(),
           "Back to t = 0 (telemetry cleared); seed replaces sensors.seed (ValueError if negative).")
      .def("finish", &PySimulation::Finish,
           "Ends the run where it is: the dict swan.run returns (status, metrics, criteria, telemetry).")
      .def("set_vehicle_command", &PySimulation::SetVehicleCommand, py::arg("delta_d"), py::arg("delta_r"),
           py::arg("prop_speed"), py::arg("duct_rate") = py::none(),
           "control='vehicle': thrust direction [rad] (roll-free frame), propeller speed [rev/s] and, when "
           "given, a fixed duct rate [rad/s] (else SWAN's torque balance), from the next step on. ValueError "
           "with the reason for a non-finite or out-of-range command (the one in force stays).")
      .def("set_drive_command", &PySimulation::SetDriveCommand, py::arg("voltages"), py::arg("prop_speed"),
           "control='drive': the three motor voltages [V] and the propeller speed [rev/s] from the next "
           "servo tick on. ValueError with the reason when out of range.")
      .def_property_readonly(
          "time", [](const PySimulation& p) { return p.sim().time(); }, "simulated time [s]")
      .def_property_readonly("done", [](const PySimulation& p) { return p.sim().done(); })
      .def_property_readonly("status", [](const PySimulation& p) { return std::string(ToString(p.sim().status())); })
      .def_property_readonly("message", [](const PySimulation& p) { return p.sim().message(); })
      .def_property_readonly("control_level",
                             [](const PySimulation& p) { return std::string(ToString(p.sim().control_level())); })
      .def_property_readonly("vehicle_period", &PySimulation::vehicle_period, "[s]")
      .def_property_readonly("vehicle_ticks", [](const PySimulation& p) { return p.sim().vehicle_ticks(); })
      .def_property_readonly("plant_steps", [](const PySimulation& p) { return p.sim().plant_steps(); })
      .def_property_readonly("state", &PySimulation::State, "the true plant state (dict)")
      .def_property_readonly("sensors", &PySimulation::Sensors,
                             "what the controller sees: the navigation solution and the drives' sensors (dict)")
      .def_property_readonly("estimate", &PySimulation::Estimate, "the navigation solution (dict)")
      .def_property_readonly("control", &PySimulation::Control, "the controller's references (dict)")
      .def_property_readonly("command", &PySimulation::Command, "the actuator command in force (dict)")
      .def_property_readonly("command_limits", &PySimulation::Limits,
                             "the ranges set_vehicle_command and set_drive_command accept (dict)");
}

}  // namespace swan::python

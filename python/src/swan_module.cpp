// _swan: the pybind11 extension behind the Python package `swan` (docs/python.md).
//
// Only glue lives here: scenarios are loaded with swan::io exactly as the CLI loads them, runs go
// through RunScenario / RunToDirectory with the GIL released, and telemetry is collected into one
// preallocated buffer that becomes a numpy array when the run is over. The wrist functions are in
// wrist_binding.cpp, swan.Simulation in simulation_binding.cpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "module.hpp"
#include "swan/common/error.hpp"
#include "swan/control/docking.hpp"
#include "swan/control/path.hpp"
#include "swan/io/output.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/sim/telemetry.hpp"
#include "swan/wrist/wrist.hpp"

namespace py = pybind11;

namespace swan::python {

std::size_t MaxRows(const ScenarioModel& m) {
  const long every = m.record_every > 0 ? m.record_every : 1;
  return static_cast<std::size_t>(m.total_steps / every + 2);
}

py::array_t<double> TelemetryArray(const BufferSink& sink) {
  // Column-major copy: every column is a contiguous 1-D array.
  const std::size_t rows = sink.rows();
  py::array_t<double> table({kCols, rows});
  auto t = table.mutable_unchecked<2>();
  const std::vector<double>& data = sink.data();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < kCols; ++c) {
      t(static_cast<py::ssize_t>(c), static_cast<py::ssize_t>(i)) = data[i * kCols + c];
    }
  }
  return table;
}

py::dict ResultDict(const ScenarioModel& m, const RunResult& r, const std::string& file) {
  py::dict d;
  d["status"] = std::string(ToString(r.status));
  d["success"] = RunSucceeded(r);
  d["message"] = r.message;
  d["sim_time"] = r.sim_time;
  d["wall_time"] = r.wall_time;
  d["plant_steps"] = r.plant_steps;
  d["servo_ticks"] = r.servo_ticks;
  d["vehicle_ticks"] = r.vehicle_ticks;
  d["rows"] = r.rows;
  py::list metrics;
  for (const Metric& x : r.metrics) {
    metrics.append(py::make_tuple(std::string(x.name), x.value, std::string(x.unit)));
  }
  d["metrics"] = metrics;
  d["failed_criteria"] = r.failed_criteria;
  d["summary_json"] = SummaryJson(m, r, file);
  return d;
}

namespace {

Scenario MakeScenario(ScenarioModel model, std::string text, std::string source, std::string file,
                      std::vector<std::string> overrides) {
  Scenario s;
  s.model = std::make_shared<const ScenarioModel>(std::move(model));
  s.text = std::move(text);
  s.source = std::move(source);
  s.file = std::move(file);
  s.overrides = std::move(overrides);
  return s;
}

// The same entry points as the CLI (LoadAndBuildScenario*), so every message is identical. A file
// is read once, by the loader's own reader, and its text kept for with_overrides and sweeps.
Scenario LoadFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text = ReadScenarioFile(path);
  ScenarioModel m = LoadAndBuildScenarioText(text, path, overrides);
  return MakeScenario(std::move(m), std::move(text), path, path, overrides);
}

Scenario LoadText(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  ScenarioModel m = LoadAndBuildScenarioText(text, name, overrides);
  return MakeScenario(std::move(m), text, name, "", overrides);
}

Scenario WithOverrides(const Scenario& s, const std::vector<std::string>& more) {
  if (more.empty()) return s;
  std::vector<std::string> all = s.overrides;
  all.insert(all.end(), more.begin(), more.end());
  ScenarioModel m = LoadAndBuildScenarioText(s.text, s.source, all);
  return MakeScenario(std::move(m), s.text, s.source, s.file, std::move(all));
}

/// Wraps an optional Python progress callable for the C++ loop. The GIL is taken only inside the
/// call; a Python exception stops further calls and is raised after the run.
struct ProgressBridge {
  py::object fn;
  std::optional<py::error_already_set> error;

  ProgressFn Make() {
    if (fn.is_none()) return {};
    return [this](double f) {
      if (error) return;
      py::gil_scoped_acquire gil;
      try {
        fn(f);
      } catch (py::error_already_set& e) {
        error.emplace(std::move(e));
      }
    };
  }
  void RethrowIfFailed() {
    if (error) {
      py::error_already_set e = std::move(*error);
      error.reset();
      throw e;
    }
  }
};

/// A run that keeps no telemetry: RunScenario with a null sink, so nothing is buffered or copied
/// (what a sweep needs: status, metrics, criteria). The GIL is released while it runs.
py::dict RunWithoutTelemetry(const Scenario& s, const py::object& progress) {
  const ScenarioModel& m = *s.model;
  ProgressBridge bridge{progress, std::nullopt};
  RunResult r;
  {
    ProgressFn fn = bridge.Make();
    py::gil_scoped_release release;
    r = RunScenario(m, nullptr, fn);
  }
  bridge.RethrowIfFailed();
  return ResultDict(m, r, s.file);
}

py::dict Run(const Scenario& s, const py::object& progress, bool telemetry) {
  if (!telemetry) return RunWithoutTelemetry(s, progress);
  const ScenarioModel& m = *s.model;
  ProgressBridge bridge{progress, std::nullopt};
  BufferSink sink(MaxRows(m));
  RunResult r;
  {
    ProgressFn fn = bridge.Make();
    py::gil_scoped_release release;
    r = RunScenario(m, m.params.outputs.telemetry ? &sink : nullptr, fn);
  }
  bridge.RethrowIfFailed();

  py::dict d = ResultDict(m, r, s.file);
  d["telemetry"] = TelemetryArray(sink);
  return d;
}

/// The metrics a run of the scenario reports, as (name, unit) in summary.json order, without
/// simulating: RunScenario on a copy of the model whose step count is zero (the list depends on
/// the scenario, e.g. docking metrics only for a dock mission, never on the run itself).
py::list MetricNames(const Scenario& s) {
  ScenarioModel m = *s.model;
  m.total_steps = 0;
  const RunResult r = RunScenario(m, nullptr, {});
  py::list out;
  for (const Metric& x : r.metrics) out.append(py::make_tuple(std::string(x.name), std::string(x.unit)));
  return out;
}

py::dict RunToDir(const Scenario& s, const std::string& out_dir, const py::object& progress) {
  const ScenarioModel& m = *s.model;
  ProgressBridge bridge{progress, std::nullopt};
  RunResult r;
  {
    RunOutputOptions o;
    o.scenario_file = s.file;
    o.progress = bridge.Make();
    py::gil_scoped_release release;
    r = RunToDirectory(m, out_dir, o);
  }
  bridge.RethrowIfFailed();
  return ResultDict(m, r, s.file);
}

// ---- mission plans (for plots) ----------------------------------------------------------------

py::tuple Tuple2(const Vec2& v) { return py::make_tuple(v.x(), v.y()); }
py::tuple Tuple3(const Vec3& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

const char* LegKindName(LegKind k) {
  switch (k) {
    case LegKind::kTransit: return "transit";
    case LegKind::kLine: return "line";
    case LegKind::kArc: return "arc";
    case LegKind::kBraking: return "braking";
    case LegKind::kSpiral: return "spiral";
  }
  return "?";
}

/// PlanDocking for the scenario's mission.dock from `start` (default: initial.position).
py::dict PlanDock(const Scenario& s, const std::optional<std::array<double, 3>>& start) {
  const ScenarioParams& p = s.model->params;
  const Vec3 a = start ? Vec3((*start)[0], (*start)[1], (*start)[2]) : p.initial.p_0G;
  const DockingPlan plan = PlanMissionDocking(p.mission.dock, a, p.initial.heading, p.controller.guidance.level_length);
  py::dict d;
  d["status"] = std::string(PlanStatusName(plan.status));
  d["method"] = plan.method == DockMethod::kCircle ? "circle" : "broken_line";
  d["constrained"] = plan.constrained;
  d["staged"] = plan.staged;
  d["turn"] = plan.turn;
  d["start"] = Tuple3(plan.start);
  d["target"] = Tuple3(plan.target);
  d["final_heading"] = plan.final_heading;
  d["staging_point"] = Tuple2(plan.staging_point);
  d["spiral"] = plan.spiral;
  d["length"] = plan.length;
  py::list legs;
  for (const Leg& l : plan.legs) {
    py::dict x;
    x["kind"] = LegKindName(l.kind);
    x["from"] = Tuple2(l.from);
    x["to"] = Tuple2(l.to);
    x["centre"] = Tuple2(l.centre);
    x["radius"] = l.radius;
    x["turn"] = l.turn;
    x["sweep"] = l.sweep;
    x["length"] = l.length;
    x["climb"] = l.climb;
    legs.append(x);
  }
  d["legs"] = legs;
  py::list vertices;
  for (const Vec2& v : plan.broken_line.vertices) vertices.append(Tuple2(v));
  d["broken_line_vertices"] = vertices;
  return d;
}

/// The scenario's 3-D path (mission.path built into a polyline, or the waypoints) in {0} [m].
py::dict PlanPath(const Scenario& s) {
  const MissionParams& mp = s.model->params.mission;
  py::dict d;
  std::vector<Vec3> pts;
  PlanStatus st = PlanStatus::kNotPlanned;
  if (mp.type == MissionType::kPath) {
    Path3 path;
    st = Path3::Build(mp.path, path);
    if (st == PlanStatus::kOk) pts = path.points();
  } else if (mp.type == MissionType::kWaypoints) {
    pts.push_back(s.model->params.initial.p_0G);
    pts.insert(pts.end(), mp.waypoints.points.begin(), mp.waypoints.points.end());
    st = pts.size() >= 2 ? PlanStatus::kOk : PlanStatus::kEmptyPath;
  }
  py::array_t<double> arr({static_cast<py::ssize_t>(pts.size()), py::ssize_t{3}});
  double* a = arr.mutable_data();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    for (int i = 0; i < 3; ++i) a[3 * k + static_cast<std::size_t>(i)] = pts[k](i);
  }
  d["status"] = std::string(PlanStatusName(st));
  d["points"] = arr;
  return d;
}

const char* MissionTypeName(MissionType t) {
  for (const auto& e : kMissionTypeNames) {
    if (e.value == t) return e.name.data();
  }
  return "?";
}

void BindScenario(py::module_& mod) {
  py::class_<Scenario>(mod, "Scenario", "A validated scenario (ScenarioParams built into a ScenarioModel).")
      .def_property_readonly(
          "name", [](const Scenario& s) { return s.model->params.name; }, "scenario name")
      .def_property_readonly("description", [](const Scenario& s) { return s.model->params.description; })
      .def_property_readonly(
          "source", [](const Scenario& s) { return s.source; }, "file path or name used in messages")
      .def_property_readonly(
          "file", [](const Scenario& s) { return s.file; }, "file path ('' when not loaded from a file)")
      .def_property_readonly(
          "text", [](const Scenario& s) { return s.text; }, "the YAML text it was loaded from")
      .def_property_readonly(
          "overrides", [](const Scenario& s) { return s.overrides; }, "applied 'key.path=value' overrides")
      .def_property_readonly(
          "duration", [](const Scenario& s) { return s.model->params.simulation.scheduler.duration; },
          "simulation.duration [s]")
      .def_property_readonly(
          "record_rate", [](const Scenario& s) { return s.model->params.simulation.scheduler.record_rate; },
          "simulation.record_rate [Hz]")
      .def_property_readonly(
          "dt", [](const Scenario& s) { return s.model->params.simulation.numerics.dt; }, "plant step [s]")
      .def_property_readonly(
          "total_steps", [](const Scenario& s) { return s.model->total_steps; }, "plant steps in the full duration")
      .def_property_readonly(
          "record_every", [](const Scenario& s) { return s.model->record_every; }, "plant steps per telemetry row")
      .def_property_readonly(
          "wrist", [](const Scenario& s) { return s.model->wrist; }, "the scenario's WristModel")
      .def_property_readonly(
          "mission_type", [](const Scenario& s) { return std::string(MissionTypeName(s.model->params.mission.type)); },
          "mission.type: open_loop, waypoints, dock or path")
      .def_property_readonly(
          "initial_position", [](const Scenario& s) { return Tuple3(s.model->params.initial.p_0G); },
          "initial.position (x, y, z) in {0} [m]")
      .def(
          "resolved_yaml", [](const Scenario& s) { return WriteResolvedYaml(s.model->params); },
          "scenario.resolved.yaml text: every key with the value used (angles in degrees)")
      .def("with_overrides", &WithOverrides, py::arg("overrides"),
           "Loads the same text again with more 'key.path=value' overrides (after the existing ones). "
           "Raises ValueError (ConfigError text) on bad input.");
}

}  // namespace
}  // namespace swan::python

PYBIND11_MODULE(_swan, mod) {
  using namespace swan;
  using namespace swan::python;
  mod.doc() =
      "Compiled core of the SWAN Python package (pybind11). Use the `swan` package instead of this "
      "module directly; see docs/python.md.";

  // ConfigError -> ValueError with exactly ConfigError::what() (the text the CLI prints).
  // IoError -> OSError. std::invalid_argument is mapped to ValueError by pybind11 itself.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::list cols;
  for (std::string_view c : kColumnNames) cols.append(std::string(c));
  mod.attr("COLUMNS") = py::tuple(cols);

  BindWrist(mod);  // the wrist kinematics and WristModel: python/src/wrist_binding.cpp
  BindScenario(mod);
  BindSimulation(mod);  // swan.Simulation: python/src/simulation_binding.cpp
  BindAnalysis(mod);    // linearize, margins, tune: python/src/analysis_binding.cpp

  mod.def("load_scenario_file", &LoadFile, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
          "Loads and validates a scenario file strictly, like `swan run` (LoadAndBuildScenario). "
          "Raises ValueError with ConfigError::what().");
  mod.def("load_scenario_text", &LoadText, py::arg("text"), py::arg("name"),
          py::arg("overrides") = std::vector<std::string>{},
          "Loads and validates YAML text (LoadAndBuildScenarioText); messages name `name`.");
  mod.def("run", &Run, py::arg("scenario"), py::arg("progress") = py::none(), py::arg("telemetry") = true,
          "Runs the scenario to its end with the GIL released (RunScenario). Returns a dict: status, "
          "success, message, sim_time, wall_time, step counts, rows, metrics [(name, value, unit)], "
          "failed_criteria, summary_json and telemetry (array of shape (len(COLUMNS), rows)). "
          "`progress(fraction)` is called now and then with the GIL held. With telemetry=False no "
          "sink is attached (rows = 0, no 'telemetry' entry): metrics and status only.");
  mod.def("metric_names", &MetricNames, py::arg("scenario"),
          "[(name, unit)] of the metrics a run of the scenario reports, in summary.json order, "
          "without running it.");
  mod.def("run_to_dir", &RunToDir, py::arg("scenario"), py::arg("out_dir"), py::arg("progress") = py::none(),
          "Runs the scenario and writes telemetry.csv, summary.json and scenario.resolved.yaml into "
          "out_dir atomically (RunToDirectory), GIL released. Raises OSError when out_dir cannot be written.");

  mod.def(
      "preset_names",
      []() {
        std::vector<std::string> names;
        for (const Preset& p : PaperPresets()) names.emplace_back(p.name);
        return names;
      },
      "Names of the built-in presets (scenarios/paper/*.yaml compiled into the library).");
  mod.def(
      "load_preset",
      [](const std::string& name, const std::vector<std::string>& overrides) {
        const Preset* p = FindPreset(name);
        if (p == nullptr) throw std::invalid_argument("unknown preset '" + name + "'");
        // The same name for messages as `swan reproduce` uses.
        return LoadText(std::string(p->yaml), "preset " + name, overrides);
      },
      py::arg("name"), py::arg("overrides") = std::vector<std::string>{},
      "Loads a built-in preset strictly (ValueError for an unknown name or bad overrides).");
  mod.def("plan_docking", &PlanDock, py::arg("scenario"), py::arg("start") = py::none(),
          "PlanDocking for the scenario's mission.dock from `start` (x, y, z) [m] (default "
          "initial.position). Plane points are (xi, zeta) = (X0, -Z0) [m].");
  mod.def("plan_path", &PlanPath, py::arg("scenario"),
          "The planned 3-D path of a path mission (Path3::Build; helices sampled) or the waypoint "
          "polyline (from initial.position), points (N, 3) in {0} [m].");

  // ---- issue 17 (figures, units of sweep axes): one block at the end, for an easy merge -------
  mod.def("scenario_key_reference", &ScenarioKeyReference,
          "Markdown table of every scenario key (key, unit, default, allowed, source, meaning), as "
          "`swan scenario-keys` prints it and docs/scenario.md shows it.");
  // ---- end of the issue 17 block ----------------------------------------------------------
}

// _swan: the pybind11 extension behind the Python package `swan` (docs/python.md).
//
// Only glue lives here: scenarios are loaded with swan::io exactly as the CLI loads them, runs go
// through RunScenario / RunToDirectory with the GIL released, and telemetry is collected into one
// preallocated buffer that becomes a numpy array when the run is over. The wrist functions take
// flat arrays of requests and loop in C++ (GIL released), the Python layer reshapes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/control/docking.hpp"
#include "swan/control/path.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/output.hpp"
#include "swan/io/run_output.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/sim/telemetry.hpp"
#include "swan/wrist/wrist.hpp"
#include "module.hpp"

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

std::string ReadWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw IoError("cannot read " + path);
  std::string out;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  std::fclose(f);
  return out;
}

// The same entry points as the CLI (LoadAndBuildScenario*), so every message is identical.
Scenario LoadFile(const std::string& path, const std::vector<std::string>& overrides) {
  ScenarioModel m = LoadAndBuildScenario(path, overrides);
  return MakeScenario(std::move(m), ReadWholeFile(path), path, path, overrides);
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

// ---- wrist ------------------------------------------------------------------------------------

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

const double* Data1(const Array& a, py::ssize_t n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n) throw std::invalid_argument(std::string(what) + ": expected a 1-D array of the common length");
  return a.data();
}

const double* DataN3(const Array& a, py::ssize_t* n, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw std::invalid_argument(std::string(what) + ": expected an array of shape (N, 3)");
  *n = a.shape(0);
  return a.data();
}

const double* DataN33(const Array& a, py::ssize_t n, const char* what) {
  if (a.ndim() != 3 || a.shape(0) != n || a.shape(1) != 3 || a.shape(2) != 3) {
    throw std::invalid_argument(std::string(what) + ": expected an array of shape (N, 3, 3)");
  }
  return a.data();
}

Mat3 ReadMat(const double* p) {
  Mat3 R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = p[3 * i + j];
  }
  return R;
}

void WriteMat(const Mat3& R, double* p) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p[3 * i + j] = R(i, j);
  }
}

py::dict ThrustIk(const WristModel& m, const Array& delta_d, const Array& delta_r, const Array& duct,
                  const Array& roll, bool apply_limit) {
  const py::ssize_t n = delta_d.ndim() == 1 ? delta_d.shape(0) : -1;
  const double* dd = Data1(delta_d, n, "delta_d");
  const double* dr = Data1(delta_r, n, "delta_r");
  const double* du = Data1(duct, n, "duct");
  const double* ro = Data1(roll, n, "roll");
  py::array_t<double> theta({n, py::ssize_t{3}});
  py::array_t<double> tilt(n), cmd_d(n), cmd_r(n);
  py::array_t<int> status(n), clamped(n);
  double* th = theta.mutable_data();
  double* ti = tilt.mutable_data();
  double* cd = cmd_d.mutable_data();
  double* cr = cmd_r.mutable_data();
  int* st = status.mutable_data();
  int* cl = clamped.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      Deflection d{dd[k], dr[k]};
      LimitStatus ls = LimitStatus::kInside;
      if (apply_limit) d = ApplyTiltLimit(m, d, &ls);
      const IkResult r = SolveThrustIk(m, d, du[k], ro[k]);
      for (int i = 0; i < 3; ++i) th[3 * k + i] = r.theta(i);
      ti[k] = r.tilt;
      cd[k] = d.delta_d;
      cr[k] = d.delta_r;
      st[k] = static_cast<int>(r.status);
      cl[k] = ls == LimitStatus::kClamped ? 1 : 0;
    }
  }
  py::dict out;
  out["theta"] = theta;
  out["tilt"] = tilt;
  out["delta_d"] = cmd_d;
  out["delta_r"] = cmd_r;
  out["status"] = status;
  out["clamped"] = clamped;
  return out;
}

py::dict Fk(const WristModel& m, const Array& theta) {
  py::ssize_t n = 0;
  const double* th = DataN3(theta, &n, "theta");
  py::array_t<double> R({n, py::ssize_t{3}, py::ssize_t{3}});
  py::array_t<double> dd(n), dr(n), duct(n), residual(n);
  py::array_t<int> iterations(n), status(n);
  double* Rp = R.mutable_data();
  double* ddp = dd.mutable_data();
  double* drp = dr.mutable_data();
  double* dup = duct.mutable_data();
  double* rep = residual.mutable_data();
  int* itp = iterations.mutable_data();
  int* stp = status.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Vec3 q(th[3 * k], th[3 * k + 1], th[3 * k + 2]);
      const FkResult r = SolveFk(m, q);
      WriteMat(r.R_sp, Rp + 9 * k);
      ddp[k] = r.deflection.delta_d;
      drp[k] = r.deflection.delta_r;
      dup[k] = r.duct_angle;
      rep[k] = r.residual;
      itp[k] = r.iterations;
      stp[k] = static_cast<int>(r.status);
    }
  }
  py::dict out;
  out["R_sp"] = R;
  out["delta_d"] = dd;
  out["delta_r"] = dr;
  out["duct_angle"] = duct;
  out["residual"] = residual;
  out["iterations"] = iterations;
  out["status"] = status;
  return out;
}

py::array_t<double> Jacobian(const WristModel& m, const Array& theta, const Array& R_sp) {
  py::ssize_t n = 0;
  const double* th = DataN3(theta, &n, "theta");
  const double* Rp = DataN33(R_sp, n, "R_sp");
  py::array_t<double> J({n, py::ssize_t{3}, py::ssize_t{3}});
  double* Jp = J.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Vec3 q(th[3 * k], th[3 * k + 1], th[3 * k + 2]);
      WriteMat(CalcJacobian(m, q, ReadMat(Rp + 9 * k)), Jp + 9 * k);
    }
  }
  return J;
}

py::array_t<double> Singularity(const WristModel& m, const Array& theta, const Array& R_sp) {
  py::ssize_t n = 0;
  const double* th = DataN3(theta, &n, "theta");
  const double* Rp = DataN33(R_sp, n, "R_sp");
  py::array_t<double> S({n, py::ssize_t{3}});
  double* Sp = S.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Vec3 q(th[3 * k], th[3 * k + 1], th[3 * k + 2]);
      const SingularityMeasures s = CalcSingularity(m, q, ReadMat(Rp + 9 * k));
      Sp[3 * k] = s.serial;
      Sp[3 * k + 1] = s.parallel;
      Sp[3 * k + 2] = s.inv_cond;
    }
  }
  return S;
}

py::array_t<int> Reachable(const WristModel& m, const Array& R_sp) {
  const py::ssize_t n = R_sp.ndim() == 3 ? R_sp.shape(0) : -1;
  const double* Rp = DataN33(R_sp, n, "R_sp");
  py::array_t<int> out(n);
  int* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) o[k] = IsReachable(m, ReadMat(Rp + 9 * k)) ? 1 : 0;
  }
  return out;
}

py::array_t<double> ThrustOrientation(const Array& delta_d, const Array& delta_r, const Array& tilt_used,
                                      const Array& duct, const Array& roll) {
  const py::ssize_t n = delta_d.ndim() == 1 ? delta_d.shape(0) : -1;
  const double* dd = Data1(delta_d, n, "delta_d");
  const double* dr = Data1(delta_r, n, "delta_r");
  const double* ti = Data1(tilt_used, n, "tilt_used");
  const double* du = Data1(duct, n, "duct");
  const double* ro = Data1(roll, n, "roll");
  py::array_t<double> R({n, py::ssize_t{3}, py::ssize_t{3}});
  double* Rp = R.mutable_data();
  for (py::ssize_t k = 0; k < n; ++k) {
    WriteMat(ThrustIkOrientation(Deflection{dd[k], dr[k]}, ti[k], du[k], ro[k]), Rp + 9 * k);
  }
  return R;
}

/// The conditioning grid of `swan wrist map`: for each (tilt, azimuth, torsion) the orientation
/// TiltTorsion(a, ε, σ), its closed-form IK and the singularity measures there.
py::dict OrientationMap(const WristModel& m, const Array& tilt, const Array& azimuth, const Array& torsion) {
  const py::ssize_t n = tilt.ndim() == 1 ? tilt.shape(0) : -1;
  const double* ti = Data1(tilt, n, "tilt");
  const double* az = Data1(azimuth, n, "azimuth");
  const double* to = Data1(torsion, n, "torsion");
  py::array_t<double> theta({n, py::ssize_t{3}});
  py::array_t<double> S({n, py::ssize_t{3}});
  py::array_t<double> used(n);
  py::array_t<int> status(n);
  double* th = theta.mutable_data();
  double* Sp = S.mutable_data();
  double* us = used.mutable_data();
  int* st = status.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const Mat3 R = TiltTorsion(az[k], ti[k], to[k]);
      const IkResult ik = SolveIk(m, R);
      const SingularityMeasures sm = CalcSingularity(m, ik.theta, R);
      for (int i = 0; i < 3; ++i) th[3 * k + i] = ik.theta(i);
      Sp[3 * k] = sm.serial;
      Sp[3 * k + 1] = sm.parallel;
      Sp[3 * k + 2] = sm.inv_cond;
      us[k] = ik.tilt;
      st[k] = static_cast<int>(ik.status);
    }
  }
  py::dict out;
  out["theta"] = theta;
  out["measures"] = S;
  out["tilt_used"] = used;
  out["status"] = status;
  return out;
}

/// A wrist built from the `wrist` block of YAML text, validated like a scenario file.
WristModel WristFromYaml(const std::string& text, const std::string& name) {
  const ScenarioParams p = LoadScenarioText(text, name, {});
  try {
    return WristModel::Build(p.wrist, "wrist");
  } catch (const ConfigError& e) {
    throw AnnotateLines(e, text);
  }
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
  }
  return "?";
}

/// PlanDocking for the scenario's mission.dock from `start` (default: initial.position).
py::dict PlanDock(const Scenario& s, const std::optional<std::array<double, 3>>& start) {
  const ScenarioParams& p = s.model->params;
  const Vec3 a = start ? Vec3((*start)[0], (*start)[1], (*start)[2]) : p.initial.p_0G;
  const DockingPlan plan = PlanDocking(p.mission.dock, a);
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

  py::class_<WristModel>(mod, "WristModel",
                         "Validated, immutable wrist model (swan::WristModel). Obtain it from a "
                         "Scenario (`scenario.wrist`) or `default_wrist()`.")
      .def_property_readonly("theta_home", [](const WristModel& m) {
        return py::make_tuple(m.theta_home()(0), m.theta_home()(1), m.theta_home()(2));
      }, "joint angles at the home pose theta_i^home [rad]")
      .def_property_readonly("tilt_workspace", &WristModel::tilt_workspace, "largest tilt reachable at all torsions [rad]")
      .def_property_readonly("tilt_usable", &WristModel::tilt_usable, "largest tilt meeting the singularity policy at every torsion [rad]")
      .def_property_readonly("tilt_reach_max", &WristModel::tilt_reach_max, "largest tilt reachable at some torsion [rad]")
      .def_property_readonly("tilt_limit", &WristModel::tilt_limit, "largest tilt the active user limit allows [rad]")
      .def_property_readonly("alpha1", [](const WristModel& m) { return m.params().alpha1; }, "proximal arc [rad]")
      .def_property_readonly("alpha2", [](const WristModel& m) { return m.params().alpha2; }, "distal arc [rad]")
      .def_property_readonly("eta0", [](const WristModel& m) { return m.params().eta0; }, "azimuth of leg 1 [rad]")
      .def_property_readonly("branch", [](const WristModel& m) { return m.params().branch; }, "IK branch (+1 or -1)")
      .def_property_readonly("limit", [](const WristModel& m) {
        return m.params().limit == TiltLimitKind::kCone ? std::string("cone") : std::string("box");
      }, "active tilt limit kind: 'cone' or 'box'")
      .def_property_readonly("tilt_max", [](const WristModel& m) { return m.params().tilt_max; }, "cone limit [rad]")
      .def_property_readonly("delta_d_max", [](const WristModel& m) { return m.params().delta_d_max; }, "box limit on delta_d [rad]")
      .def_property_readonly("delta_r_max", [](const WristModel& m) { return m.params().delta_r_max; }, "box limit on delta_r [rad]");

  py::class_<Scenario>(mod, "Scenario", "A validated scenario (ScenarioParams built into a ScenarioModel).")
      .def_property_readonly("name", [](const Scenario& s) { return s.model->params.name; }, "scenario name")
      .def_property_readonly("description", [](const Scenario& s) { return s.model->params.description; })
      .def_property_readonly("source", [](const Scenario& s) { return s.source; }, "file path or name used in messages")
      .def_property_readonly("file", [](const Scenario& s) { return s.file; }, "file path ('' when not loaded from a file)")
      .def_property_readonly("text", [](const Scenario& s) { return s.text; }, "the YAML text it was loaded from")
      .def_property_readonly("overrides", [](const Scenario& s) { return s.overrides; }, "applied 'key.path=value' overrides")
      .def_property_readonly("duration", [](const Scenario& s) { return s.model->params.simulation.scheduler.duration; }, "simulation.duration [s]")
      .def_property_readonly("record_rate", [](const Scenario& s) { return s.model->params.simulation.scheduler.record_rate; }, "simulation.record_rate [Hz]")
      .def_property_readonly("dt", [](const Scenario& s) { return s.model->params.simulation.numerics.dt; }, "plant step [s]")
      .def_property_readonly("total_steps", [](const Scenario& s) { return s.model->total_steps; }, "plant steps in the full duration")
      .def_property_readonly("record_every", [](const Scenario& s) { return s.model->record_every; }, "plant steps per telemetry row")
      .def_property_readonly("wrist", [](const Scenario& s) { return s.model->wrist; }, "the scenario's WristModel")
      .def_property_readonly("mission_type", [](const Scenario& s) { return std::string(MissionTypeName(s.model->params.mission.type)); },
                             "mission.type: open_loop, waypoints, dock or path")
      .def_property_readonly("initial_position", [](const Scenario& s) { return Tuple3(s.model->params.initial.p_0G); },
                             "initial.position (x, y, z) in {0} [m]")
      .def("resolved_yaml", [](const Scenario& s) { return WriteResolvedYaml(s.model->params); },
           "scenario.resolved.yaml text: every key with the value used (angles in degrees)")
      .def("with_overrides", &WithOverrides, py::arg("overrides"),
           "Loads the same text again with more 'key.path=value' overrides (after the existing ones). "
           "Raises ValueError (ConfigError text) on bad input.");

  BindSimulation(mod);  // swan.Simulation: python/src/simulation_binding.cpp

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

  mod.def("preset_names", []() {
    std::vector<std::string> names;
    for (const Preset& p : PaperPresets()) names.emplace_back(p.name);
    return names;
  }, "Names of the built-in presets (scenarios/paper/*.yaml compiled into the library).");
  mod.def("load_preset", [](const std::string& name, const std::vector<std::string>& overrides) {
    const Preset* p = FindPreset(name);
    if (p == nullptr) throw std::invalid_argument("unknown preset '" + name + "'");
    // The same name for messages as `swan reproduce` uses.
    return LoadText(std::string(p->yaml), "preset " + name, overrides);
  }, py::arg("name"), py::arg("overrides") = std::vector<std::string>{},
     "Loads a built-in preset strictly (ValueError for an unknown name or bad overrides).");
  mod.def("plan_docking", &PlanDock, py::arg("scenario"), py::arg("start") = py::none(),
          "PlanDocking for the scenario's mission.dock from `start` (x, y, z) [m] (default "
          "initial.position). Plane points are (xi, zeta) = (X0, -Z0) [m].");
  mod.def("plan_path", &PlanPath, py::arg("scenario"),
          "The planned 3-D path of a path mission (Path3::Build; helices sampled) or the waypoint "
          "polyline (from initial.position), points (N, 3) in {0} [m].");

  mod.def("default_wrist", []() { return WristModel::Build(WristParams{}); },
          "The paper's wrist (WristParams defaults).");
  mod.def("wrist_thrust_ik", &ThrustIk, py::arg("model"), py::arg("delta_d"), py::arg("delta_r"),
          py::arg("duct"), py::arg("roll"), py::arg("apply_limit"),
          "Vectorised SolveThrustIk over 1-D arrays [rad] (optionally after ApplyTiltLimit). Returns "
          "theta (N,3), tilt, delta_d, delta_r (used), status (IkStatus ints), clamped.");
  mod.def("wrist_map", &OrientationMap, py::arg("model"), py::arg("tilt"), py::arg("azimuth"), py::arg("torsion"),
          "Vectorised `swan wrist map` kernel: SolveIk of TiltTorsion(azimuth, tilt, torsion) and "
          "CalcSingularity there. Returns theta (N,3), measures (N,3: serial, parallel, inv_cond), "
          "tilt_used, status (IkStatus ints).");
  mod.def("wrist_from_yaml", &WristFromYaml, py::arg("text"), py::arg("name"),
          "WristModel::Build of the `wrist` block of scenario YAML text (strict loader; ValueError).");
  mod.def("wrist_fk", &Fk, py::arg("model"), py::arg("theta"),
          "Vectorised SolveFk over theta (N,3) [rad]. Returns R_sp (N,3,3), delta_d, delta_r, "
          "duct_angle, residual, iterations, status (FkStatus ints).");
  mod.def("wrist_jacobian", &Jacobian, py::arg("model"), py::arg("theta"), py::arg("R_sp"),
          "Vectorised CalcJacobian: J_thetadot_omega (N,3,3) = B^-1 A.");
  mod.def("wrist_singularity", &Singularity, py::arg("model"), py::arg("theta"), py::arg("R_sp"),
          "Vectorised CalcSingularity: (N,3) columns serial z1, parallel z2, inv_cond 1/kappa.");
  mod.def("wrist_reachable", &Reachable, py::arg("model"), py::arg("R_sp"),
          "Vectorised IsReachable over R_sp (N,3,3).");
  mod.def("wrist_thrust_orientation", &ThrustOrientation, py::arg("delta_d"), py::arg("delta_r"),
          py::arg("tilt_used"), py::arg("duct"), py::arg("roll"),
          "Vectorised ThrustIkOrientation: the platform orientation R_sp a thrust IK commands.");
  mod.def("to_tilt_azimuth", [](double delta_d, double delta_r) {
    const TiltAzimuth ta = ToTiltAzimuth(Deflection{delta_d, delta_r});
    return py::make_tuple(ta.tilt, ta.azimuth);
  }, py::arg("delta_d"), py::arg("delta_r"), "(tilt, azimuth) of deflections (delta_d, delta_r) [rad].");
  mod.def("to_deflection", [](double tilt, double azimuth) {
    const Deflection d = ToDeflection(TiltAzimuth{tilt, azimuth});
    return py::make_tuple(d.delta_d, d.delta_r);
  }, py::arg("tilt"), py::arg("azimuth"), "(delta_d, delta_r) of a tilt and azimuth [rad].");
  mod.def("ik_status_name", [](int s) { return std::string(ToString(static_cast<IkStatus>(s))); }, py::arg("status"));
  mod.def("fk_status_name", [](int s) { return std::string(ToString(static_cast<FkStatus>(s))); }, py::arg("status"));
  // ---- issue 17 (figures, units of sweep axes): one block at the end, for an easy merge -------
  mod.def("scenario_key_reference", &ScenarioKeyReference,
          "Markdown table of every scenario key (key, unit, default, allowed, source, meaning), as "
          "`swan scenario-keys` prints it and docs/scenario.md shows it.");
  // ---- end of the issue 17 block ----------------------------------------------------------
}

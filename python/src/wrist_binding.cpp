// _swan's wrist functions: the kinematics of swan/wrist/wrist.hpp over flat numpy arrays of
// requests, looping in C++ with the GIL released (python/swan/wrist.py reshapes), and the
// WristModel class.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "module.hpp"
#include "swan/common/error.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

const double* Data1(const Array& a, py::ssize_t n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw std::invalid_argument(std::string(what) + ": expected a 1-D array of the common length");
  return a.data();
}

const double* DataN3(const Array& a, py::ssize_t* n, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw std::invalid_argument(std::string(what) + ": expected an array of shape (N, 3)");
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

py::dict ThrustIk(const WristModel& m, const Array& delta_d, const Array& delta_r, const Array& duct, const Array& roll,
                  bool apply_limit) {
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

}  // namespace

void BindWrist(py::module_& mod) {
  py::class_<WristModel>(mod, "WristModel",
                         "Validated, immutable wrist model (swan::WristModel). Obtain it from a "
                         "Scenario (`scenario.wrist`) or `default_wrist()`.")
      .def_property_readonly(
          "theta_home",
          [](const WristModel& m) { return py::make_tuple(m.theta_home()(0), m.theta_home()(1), m.theta_home()(2)); },
          "joint angles at the home pose theta_i^home [rad]")
      .def_property_readonly("tilt_workspace", &WristModel::tilt_workspace,
                             "largest tilt reachable at all torsions [rad]")
      .def_property_readonly("tilt_usable", &WristModel::tilt_usable,
                             "largest tilt meeting the singularity policy at every torsion [rad]")
      .def_property_readonly("tilt_reach_max", &WristModel::tilt_reach_max,
                             "largest tilt reachable at some torsion [rad]")
      .def_property_readonly("tilt_limit", &WristModel::tilt_limit, "largest tilt the active user limit allows [rad]")
      .def_property_readonly(
          "alpha1", [](const WristModel& m) { return m.params().alpha1; }, "proximal arc [rad]")
      .def_property_readonly(
          "alpha2", [](const WristModel& m) { return m.params().alpha2; }, "distal arc [rad]")
      .def_property_readonly(
          "eta0", [](const WristModel& m) { return m.params().eta0; }, "azimuth of leg 1 [rad]")
      .def_property_readonly(
          "branch", [](const WristModel& m) { return m.params().branch; }, "IK branch (+1 or -1)")
      .def_property_readonly(
          "limit",
          [](const WristModel& m) {
            return m.params().limit == TiltLimitKind::kCone ? std::string("cone") : std::string("box");
          },
          "active tilt limit kind: 'cone' or 'box'")
      .def_property_readonly(
          "tilt_max", [](const WristModel& m) { return m.params().tilt_max; }, "cone limit [rad]")
      .def_property_readonly(
          "delta_d_max", [](const WristModel& m) { return m.params().delta_d_max; }, "box limit on delta_d [rad]")
      .def_property_readonly(
          "delta_r_max", [](const WristModel& m) { return m.params().delta_r_max; }, "box limit on delta_r [rad]");

  mod.def(
      "default_wrist", []() { return WristModel::Build(WristParams{}); }, "The paper's wrist (WristParams defaults).");
  mod.def("wrist_thrust_ik", &ThrustIk, py::arg("model"), py::arg("delta_d"), py::arg("delta_r"), py::arg("duct"),
          py::arg("roll"), py::arg("apply_limit"),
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
  mod.def("wrist_thrust_orientation", &ThrustOrientation, py::arg("delta_d"), py::arg("delta_r"), py::arg("tilt_used"),
          py::arg("duct"), py::arg("roll"),
          "Vectorised ThrustIkOrientation: the platform orientation R_sp a thrust IK commands.");
  mod.def(
      "to_tilt_azimuth",
      [](double delta_d, double delta_r) {
        const TiltAzimuth ta = ToTiltAzimuth(Deflection{delta_d, delta_r});
        return py::make_tuple(ta.tilt, ta.azimuth);
      },
      py::arg("delta_d"), py::arg("delta_r"), "(tilt, azimuth) of deflections (delta_d, delta_r) [rad].");
  mod.def(
      "to_deflection",
      [](double tilt, double azimuth) {
        const Deflection d = ToDeflection(TiltAzimuth{tilt, azimuth});
        return py::make_tuple(d.delta_d, d.delta_r);
      },
      py::arg("tilt"), py::arg("azimuth"), "(delta_d, delta_r) of a tilt and azimuth [rad].");
  mod.def(
      "ik_status_name", [](int s) { return std::string(ToString(static_cast<IkStatus>(s))); }, py::arg("status"));
  mod.def(
      "fk_status_name", [](int s) { return std::string(ToString(static_cast<FkStatus>(s))); }, py::arg("status"));
}

}  // namespace swan::python

// _swan.linearize, _swan.margins and _swan.tune: the analysis layer (docs/analysis.md) for Python.
// Each computes with the builders `swan linearize|margins|tune` use (BuildLinearization,
// AllLoopReports, TuneAttitude) with the GIL released, and returns the CLI's JSON text plus the
// state-space of every loop as numpy arrays. Options are range-checked against the CLI's own ranges
// (swan/analysis/option_ranges.hpp), with CLI11's text, so a bad value raises ValueError with the
// message the CLI prints.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "module.hpp"
#include "swan/analysis/all_loops.hpp"
#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/attitude_tune.hpp"
#include "swan/analysis/linearization_report.hpp"
#include "swan/analysis/option_ranges.hpp"
#include "swan/analysis/servo_tune.hpp"
#include "swan/common/format.hpp"

namespace swan::python {
namespace {

/// CLI::Range's check and message ("--speed: Value 60 not in range 0.001000 to 50.000000").
void CheckRange(const char* option, double value, double lo, double hi) {
  if (value >= lo && value <= hi) return;
  throw std::invalid_argument(std::string(option) + ": Value " + FormatShortest(value) + " not in range " +
                              std::to_string(lo) + " to " + std::to_string(hi));
}

void CheckSpeeds(const char* option, const std::vector<double>& speeds) {
  for (const double s : speeds) CheckRange(option, s, analysis_options::kSpeed.lo, analysis_options::kSpeed.hi);
}

py::dict StateSpaceDict(const StateSpace& s) {
  py::dict d;
  d["A"] = py::cast(s.A);
  d["B"] = py::cast(s.B);
  d["C"] = py::cast(s.C);
  d["D"] = py::cast(s.D);
  d["dt"] = s.dt;
  d["state_names"] = s.state_names;
  d["input_names"] = s.input_names;
  d["output_names"] = s.output_names;
  return d;
}

/// `swan linearize --hover`: the hover trim in a current (the scenario's when `current` is None).
py::dict LinearizeHover(const Scenario& s, const std::optional<std::vector<double>>& current, double heading_deg,
                        bool into_current, const std::string& name) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  if (current) {
    if (current->size() != 3) throw std::invalid_argument("--current: needs 3 components (CX,CY,CZ)");
    for (int k = 0; k < 3; ++k) {
      CheckRange("--current", (*current)[k], analysis_options::kCurrent.lo, analysis_options::kCurrent.hi);
      c[k] = (*current)[k];
    }
  }
  CheckRange("--heading", heading_deg, analysis_options::kHeadingDeg.lo, analysis_options::kHeadingDeg.hi);
  HoverLinearizationReport r;
  std::string text;
  {
    py::gil_scoped_release release;
    r = BuildHoverLinearization(*s.model, HoverRequestFor(*s.model, current ? &c : nullptr, heading_deg, into_current));
    if (r.trim.ok) text = HoverLinearizationJsonText(r, name.empty() ? s.source : name);
  }
  if (!r.trim.ok) throw std::invalid_argument("no hover trim: " + r.trim.reason);
  py::dict d;
  d["json"] = text;
  d["vehicle"] = StateSpaceDict(r.vehicle);
  return d;
}

py::dict LoopsDict(const std::vector<LoopReport>& loops) {
  py::dict d;
  for (const LoopReport& r : loops) d[py::str(r.name)] = StateSpaceDict(r.loop);
  return d;
}

py::dict Linearize(const Scenario& s, double speed, double climb_deg, const std::string& branch,
                   const std::string& name) {
  CheckRange("--speed", speed, analysis_options::kSpeed.lo, analysis_options::kSpeed.hi);
  CheckRange("--climb", climb_deg, analysis_options::kClimbDeg.lo, analysis_options::kClimbDeg.hi);
  if (branch != "low" && branch != "high") {
    throw std::invalid_argument("--branch: " + branch + " not in {low,high}");
  }
  const LinearizationRequest req{speed, climb_deg, branch == "high" ? TrimBranch::kHigh : TrimBranch::kLow};
  LinearizationReport r;
  std::string text;
  {
    py::gil_scoped_release release;
    r = BuildLinearization(*s.model, req);
    if (r.trim.ok) text = LinearizationJsonText(r, name.empty() ? s.source : name);
  }
  if (!r.trim.ok) throw std::invalid_argument("no trim: " + r.trim.reason);
  py::dict d;
  d["json"] = text;
  d["vehicle"] = StateSpaceDict(r.vehicle);
  py::dict loops;
  for (const TrimAttitudeLoop& l : r.loops) {
    loops[l.axis == AttitudeAxis::kHeading ? "heading" : "pitch"] = StateSpaceDict(l.open_loop);
  }
  d["loops"] = loops;
  return d;
}

py::dict Margins(const Scenario& s, const std::vector<double>& speeds, const std::string& wrist) {
  CheckSpeeds("--speeds", speeds);
  if (wrist != kWristLag && wrist != kWristServoLoop)  // CLI11's text
    throw std::invalid_argument("--wrist: " + wrist + " not in {" + kWristLag + "," + kWristServoLoop + "}");
  LoopReports all;
  std::string text;
  {
    py::gil_scoped_release release;
    all = AllLoopReports(*s.model, speeds, WristModelFromName(wrist));
    text = MarginsJsonText(all.loops);
  }
  py::dict d;
  d["json"] = text;
  d["loops"] = LoopsDict(all.loops);
  d["refused"] = all.refused;
  return d;
}

void CheckTargets(const TuneTargets& t, const std::vector<double>& speeds) {
  CheckRange("--pm", t.pm_min_deg, analysis_options::kPhaseMarginDeg.lo, analysis_options::kPhaseMarginDeg.hi);
  CheckRange("--gm", t.gm_min_db, analysis_options::kGainMarginDb.lo, analysis_options::kGainMarginDb.hi);
  CheckRange("--dm", t.dm_min_samples, analysis_options::kDelayMarginSamples.lo,
             analysis_options::kDelayMarginSamples.hi);
  CheckRange("--wc", t.crossover_min, analysis_options::kCrossover.lo, analysis_options::kCrossover.hi);
  CheckRange("--ki-min", t.integral_min_ratio, analysis_options::kIntegralMinRatio.lo,
             analysis_options::kIntegralMinRatio.hi);
  CheckRange("--wc-keep", t.crossover_keep, analysis_options::kCrossoverKeep.lo, analysis_options::kCrossoverKeep.hi);
  CheckRange("--nominal", t.nominal_speed, analysis_options::kSpeed.lo, analysis_options::kSpeed.hi);
  CheckSpeeds("--speeds", speeds);
  bool listed = false;
  for (const double v : speeds) listed = listed || v == t.nominal_speed;
  if (!listed) throw std::invalid_argument("--nominal " + FormatShortest(t.nominal_speed) + " is not one of --speeds");
}

void CheckServoTargets(const ServoTuneTargets& t) {
  CheckRange("--servo-pm", t.pm_min_deg, analysis_options::kPhaseMarginDeg.lo, analysis_options::kPhaseMarginDeg.hi);
  CheckRange("--servo-gm", t.gm_min_db, analysis_options::kGainMarginDb.lo, analysis_options::kGainMarginDb.hi);
  CheckRange("--servo-dm", t.dm_min_samples, analysis_options::kDelayMarginSamples.lo,
             analysis_options::kDelayMarginSamples.hi);
  CheckRange("--servo-wc-keep", t.crossover_keep, analysis_options::kCrossoverKeep.lo,
             analysis_options::kCrossoverKeep.hi);
}

/// `servo`: the drive servo's targets with --servo, empty without.
py::dict Tune(const Scenario& s, const std::vector<double>& speeds, const TuneTargets& targets,
              const std::optional<ServoTuneTargets>& servo) {
  CheckTargets(targets, speeds);
  if (servo) CheckServoTargets(*servo);
  AttitudeTuneResult r;
  ServoTuneResult servo_result;
  std::vector<LoopReport> tuned_loops;
  std::string json, yaml, tuned_margins;
  {
    py::gil_scoped_release release;
    r = TuneAttitude(*s.model, targets, speeds);
    if (r.refused.empty()) {
      json = TuneJsonText(r);
      yaml = TunedGainsYaml(r.tuned);
      if (servo) {
        servo_result = TuneServo(*s.model, *servo);
        json = AddServoToTuneJson(json, servo_result);
        yaml += TunedServoYaml(servo_result.tuned);
      }
      // The loops with the tuned gains, as `swan margins` builds them for the tuned scenario.
      ScenarioModel tuned = *s.model;
      tuned.params.controller.attitude = r.tuned;
      tuned_loops = AttitudeLoopReports(tuned, speeds).loops;
      tuned_margins = MarginsJsonText(tuned_loops);
    }
  }
  if (!r.refused.empty()) {
    std::string why;
    for (const std::string& line : r.refused) why += (why.empty() ? "tune: " : "\ntune: ") + line;
    throw std::invalid_argument(why);
  }
  py::dict d;
  d["json"] = json;
  d["tuned_gains_yaml"] = yaml;
  std::vector<std::string> overrides = TunedGainsOverrides(r.tuned);
  if (servo) {
    for (const std::string& o : TunedServoOverrides(servo_result.tuned)) overrides.push_back(o);
  }
  d["overrides"] = overrides;
  d["met"] = r.met() && (!servo || servo_result.met());
  d["loops"] = LoopsDict(tuned_loops);
  d["margins_json"] = tuned_margins;
  return d;
}

}  // namespace

void BindAnalysis(py::module_& mod) {
  mod.def("linearize_hover", &LinearizeHover, py::arg("scenario"), py::arg("current"), py::arg("heading_deg"),
          py::arg("into_current"), py::arg("name") = std::string(),
          "`swan linearize --hover`: dict json (linearization.json text) and vehicle (state-space dict). "
          "ValueError for a bad option or when no hover trim exists. GIL released.");
  mod.def("linearize", &Linearize, py::arg("scenario"), py::arg("speed"), py::arg("climb_deg") = 0.0,
          py::arg("branch") = "low", py::arg("name") = "",
          "`swan linearize`: dict json (its \"scenario\" is `name`, default the scenario's source) (linearization.json "
          "text), vehicle and loops {heading, pitch} as "
          "state-space dicts (A, B, C, D, dt, names). ValueError for a bad option or no trim. GIL released.");
  mod.def("margins", &Margins, py::arg("scenario"), py::arg("speeds") = std::vector<double>{0.3, 1.0, 2.0},
          py::arg("wrist") = std::string(kWristLag),
          "`swan margins`: dict json (margins.json text), loops {name: state-space dict}, refused "
          "(speeds without a level trim). ValueError for a bad speed. GIL released.");
  mod.def(
      "tune",
      [](const Scenario& s, const std::vector<double>& speeds, double pm, double gm, double dm, double wc,
         double ki_min, double nominal, double wc_keep, const std::string& schedule, bool servo, double servo_pm,
         double servo_gm, double servo_dm, double servo_wc_keep) {
        if (schedule != "fit" && schedule != "keep")
          throw std::invalid_argument("--schedule: " + schedule + " not in {fit,keep}");  // CLI11's text
        TuneTargets t;
        t.pm_min_deg = pm;
        t.gm_min_db = gm;
        t.dm_min_samples = dm;
        t.crossover_min = wc;
        t.integral_min_ratio = ki_min;
        t.nominal_speed = nominal;
        t.crossover_keep = wc_keep;
        t.fit_schedule = schedule == "fit";
        std::optional<ServoTuneTargets> st;
        if (servo)
          st = ServoTuneTargets{.pm_min_deg = servo_pm,
                                .gm_min_db = servo_gm,
                                .dm_min_samples = servo_dm,
                                .crossover_keep = servo_wc_keep};
        return Tune(s, speeds, t, st);
      },
      py::arg("scenario"), py::arg("speeds") = std::vector<double>{0.3, 1.0, 2.0},
      py::arg("pm") = TuneTargets{}.pm_min_deg, py::arg("gm") = TuneTargets{}.gm_min_db,
      py::arg("dm") = TuneTargets{}.dm_min_samples, py::arg("wc") = TuneTargets{}.crossover_min,
      py::arg("ki_min") = TuneTargets{}.integral_min_ratio, py::arg("nominal") = TuneTargets{}.nominal_speed,
      py::arg("wc_keep") = TuneTargets{}.crossover_keep, py::arg("schedule") = std::string("fit"),
      py::arg("servo") = false, py::arg("servo_pm") = ServoTuneTargets{}.pm_min_deg,
      py::arg("servo_gm") = ServoTuneTargets{}.gm_min_db, py::arg("servo_dm") = ServoTuneTargets{}.dm_min_samples,
      py::arg("servo_wc_keep") = ServoTuneTargets{}.crossover_keep,
      "`swan tune [--servo]`: dict json (tune.json text), tuned_gains_yaml, overrides, met, loops (the tuned "
      "attitude loops, state-space dicts) and margins_json (their margins.json text). ValueError for a bad option or a "
      "speed without a trim. GIL released.");
}

}  // namespace swan::python

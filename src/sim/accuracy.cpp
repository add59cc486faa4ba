// Step-size accuracy of a scenario against a refined reference run.
#include "swan/sim/accuracy.hpp"

#include <cmath>

namespace swan {

double MetricFloor(std::string_view unit) {
  if (unit == "deg") return 0.01;
  if (unit == "m" || unit == "m/s") return 1e-3;
  if (unit == "N") return 0.01;
  if (unit == "s") return 1e-3;
  return 0.0;
}

ScenarioModel RefinedModel(const ScenarioModel& m, int factor) {
  ScenarioParams p = m.params;
  p.simulation.numerics.dt /= static_cast<double>(factor);
  return ScenarioModel::Build(p);
}

AccuracyReport CompareWithRefined(const ScenarioModel& m, int factor, double rel_tol) {
  return CompareWithRefined(m, RunScenario(m, nullptr), factor, rel_tol);
}

AccuracyReport CompareWithRefined(const ScenarioModel& m, const RunResult& run, int factor, double rel_tol) {
  AccuracyReport rep;
  rep.run = run;
  rep.reference = RunScenario(RefinedModel(m, factor), nullptr);
  rep.ok = rep.run.status == rep.reference.status && rep.run.metrics.size() == rep.reference.metrics.size();
  for (const Metric& ref : rep.reference.metrics) {
    // The drive monitor's false-alarm statistics (fault_peak_*) are maxima of sampled detector
    // ratios, set by a few servo ticks of the break-away from rest: they are not quantities that
    // converge with the plant step, so they are not compared (fault_detected still is).
    if (ref.name.substr(0, 11) == "fault_peak_") continue;
    MetricAgreement a;
    a.name = std::string(ref.name);
    a.unit = std::string(ref.unit);
    a.reference = ref.value;
    a.value = NAN;
    for (const Metric& x : rep.run.metrics) {
      if (x.name == ref.name) a.value = x.value;
    }
    a.allowed = std::fmax(rel_tol * std::abs(ref.value), MetricFloor(ref.unit));
    a.ok = std::abs(a.value - a.reference) <= a.allowed;
    rep.ok = rep.ok && a.ok;
    rep.metrics.push_back(std::move(a));
  }
  return rep;
}

}  // namespace swan

#pragma once
/// Step-size accuracy: a scenario's metrics at its own steps against a reference run whose plant
/// step is `factor` times smaller (the motor sub-steps per plant step kept, so the motor step
/// shrinks by the same factor; the control rates are unchanged). docs/performance.md explains the
/// criterion.
#include <string>
#include <string_view>
#include <vector>

#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {

/// One metric of the two runs.
struct MetricAgreement {
  std::string name;
  std::string unit;
  double value{0.0};      ///< at the scenario's own steps
  double reference{0.0};  ///< at the refined steps
  double allowed{0.0};    ///< max(rel_tol |reference|, floor of the unit)
  bool ok{false};         ///< |value − reference| ≤ allowed
};

struct AccuracyReport {
  RunResult run;        ///< the scenario as given
  RunResult reference;  ///< the refined run
  std::vector<MetricAgreement> metrics;
  bool ok{false};  ///< same status and every metric within its allowance
};

/// Below this size a metric is a residual of a quantity that is zero in exact arithmetic (roll of a
/// balanced hull, final pitch at rest, ...), not a result: 0.01° for angles, 1 mm, 1 mm/s, 0.01 N,
/// 1 ms. The relative criterion applies above it.
double MetricFloor(std::string_view unit);

/// The scenario with every plant step `factor` times smaller (dt / factor; servo, vehicle and
/// record rates unchanged). Throws ConfigError if the refined model is invalid.
ScenarioModel RefinedModel(const ScenarioModel& m, int factor);

/// Runs `m` and its refinement and compares every metric with tolerance
/// max(rel_tol·|reference|, MetricFloor(unit)).
AccuracyReport CompareWithRefined(const ScenarioModel& m, int factor = 10, double rel_tol = 0.01);

/// The same with `run` = RunScenario(m) already done (runs are deterministic, so it is not rerun).
AccuracyReport CompareWithRefined(const ScenarioModel& m, const RunResult& run, int factor = 10, double rel_tol = 0.01);

}  // namespace swan

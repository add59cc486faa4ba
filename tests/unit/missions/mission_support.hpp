#pragma once
// What the mission tests share: the shipped scenarios, a metric of a run, a current on a docking
// axis.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>

#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan::mission_test {

inline std::string PaperScenario(const char* name) {
  return std::string(SWAN_SOURCE_DIR) + "/scenarios/paper/" + name + ".yaml";
}

inline std::string StudyScenario(const char* name) {
  return std::string(SWAN_SOURCE_DIR) + "/scenarios/studies/" + name + ".yaml";
}

inline double MetricValue(const RunResult& r, std::string_view name) {
  for (const Metric& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "metric " << name << " missing";
  return std::nan("");
}

// h(phi0) (negative: against the vehicle, i.e. a head current) plus `across` m/s along its left
// normal, converted from the plane (xi, zeta) = (X0, -Z0) to world (X0, Y0, Z0).
inline std::string DockCurrent(const char* scenario, double along, double across) {
  const ScenarioModel base = LoadAndBuildScenario(PaperScenario(scenario), {});
  const double phi0 = base.params.mission.dock.final_heading;
  const double xi = along * std::cos(phi0) - across * std::sin(phi0);
  const double zeta = along * std::sin(phi0) + across * std::cos(phi0);
  return "environment.current=[" + std::to_string(xi) + ",0," + std::to_string(-zeta) + "]";
}

}  // namespace swan::mission_test

#pragma once
// Helpers shared by the sim tests: a sink that keeps every telemetry row, and the built-in
// presets loaded with overrides.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan::testing {

class CollectingSink final : public TelemetrySink {
 public:
  void Write(const TelemetryRow& row) override { rows.push_back(row); }
  std::vector<TelemetryRow> rows;
};

/// The preset `name` with `overrides` applied (a missing preset is a test failure).
inline ScenarioParams LoadPreset(const char* name, const std::vector<std::string>& overrides = {}) {
  const Preset* p = FindPreset(name);
  EXPECT_NE(p, nullptr) << name;
  return LoadScenarioText(p ? std::string(p->yaml) : std::string(), name, overrides);
}

}  // namespace swan::testing

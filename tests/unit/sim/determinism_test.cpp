// Determinism across threads: a run gives bitwise the same telemetry whether it runs alone or
// concurrently with copies of itself and with another scenario (no hidden shared state: the
// random current, the controller and the plant are all per run).
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using testing::CollectingSink;

ScenarioModel BuildPreset(const char* name, const std::vector<std::string>& overrides) {
  const Preset* p = FindPreset(name);
  if (p == nullptr) throw std::runtime_error(std::string("no preset ") + name);
  return ScenarioModel::Build(LoadScenarioText(std::string(p->yaml), name, overrides));
}

bool SameBits(const std::vector<TelemetryRow>& a, const std::vector<TelemetryRow>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(TelemetryRow)) == 0;
}

TEST(Determinism, ARunGivesTheSameBitsAloneAndInTwoThreadsBesideAThirdScenario) {
  // Random current (Gauss–Markov) and the duct loop: the run with the most internal state.
  const std::vector<std::string> overrides{"environment.current_sigma=[0.05, 0.02, 0.05]", "simulation.duration=5"};
  const ScenarioModel model = BuildPreset("wobble_duct", overrides);
  const ScenarioModel other = BuildPreset("fig4_sine_comp", {"simulation.duration=5"});

  CollectingSink serial;
  const RunResult r_serial = RunScenario(model, &serial);
  ASSERT_GT(serial.rows.size(), 100u);

  // Two copies of the same run and a different scenario, concurrently; each thread builds its own
  // model from the text as the CLI would, and one shares the model built above.
  CollectingSink a, b, c;
  RunResult ra, rb;
  std::thread ta([&] { ra = RunScenario(model, &a); });
  std::thread tb([&] { rb = RunScenario(BuildPreset("wobble_duct", overrides), &b); });
  std::thread tc([&] { RunScenario(other, &c); });
  ta.join();
  tb.join();
  tc.join();

  EXPECT_TRUE(SameBits(serial.rows, a.rows));
  EXPECT_TRUE(SameBits(serial.rows, b.rows));
  ASSERT_EQ(ra.metrics.size(), r_serial.metrics.size());
  ASSERT_EQ(rb.metrics.size(), r_serial.metrics.size());
  for (std::size_t k = 0; k < r_serial.metrics.size(); ++k) {
    const double x = r_serial.metrics[k].value;
    EXPECT_EQ(std::memcmp(&x, &ra.metrics[k].value, sizeof(double)), 0) << r_serial.metrics[k].name;
    EXPECT_EQ(std::memcmp(&x, &rb.metrics[k].value, sizeof(double)), 0) << r_serial.metrics[k].name;
  }
  // The comparison can fail: the third thread's scenario is a different run.
  ASSERT_FALSE(c.rows.empty());
  EXPECT_FALSE(SameBits(serial.rows, c.rows));
}

}  // namespace
}  // namespace swan

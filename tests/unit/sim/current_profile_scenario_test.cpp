// environment.current_profile through the scenario plumbing: YAML rows, --set, the resolved file
// and its line-numbered validation.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {
namespace {

std::string BuildError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)LoadAndBuildScenarioText(yaml, "p.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CurrentProfileScenario, RowsLoadFromBlockAndFlowYamlAndFromSet) {
  const std::vector<Vec4> expected{Vec4(-10.0, 0.2, 0.0, 0.1), Vec4(-2.5, 0.0, 0.05, -0.1)};
  const ScenarioParams block = LoadScenarioText(
      "environment:\n  current_profile:\n    - [-10, 0.2, 0, 0.1]\n    - [-2.5, 0, 0.05, -0.1]\n", "b", {});
  EXPECT_EQ(block.environment.current_profile, expected);
  const ScenarioParams flow =
      LoadScenarioText("environment: {current_profile: [[-10, 0.2, 0, 0.1], [-2.5, 0, 0.05, -0.1]]}\n", "f", {});
  EXPECT_EQ(flow.environment.current_profile, expected);
  const ScenarioParams set =
      LoadScenarioText("name: s\n", "s", {"environment.current_profile=[[-10, 0.2, 0, 0.1], [-2.5, 0, 0.05, -0.1]]"});
  EXPECT_EQ(set.environment.current_profile, expected);
  EXPECT_TRUE(LoadScenarioText("name: d\n", "d", {}).environment.current_profile.empty());
}

TEST(CurrentProfileScenario, TheResolvedFileGivesTheSameRowsBack) {
  ScenarioParams p;
  p.environment.current_profile = {Vec4(-7.25, 0.1, -0.2, 0.3), Vec4(1.0 / 3.0, 0.0, 0.0, 0.0)};
  const std::string text = WriteResolvedYaml(p);
  EXPECT_NE(text.find("  current_profile:  # m, m/s\n    - [-7.25, 0.1, -0.2, 0.3]\n"), std::string::npos) << text;
  EXPECT_EQ(LoadScenarioText(text, "r", {}).environment.current_profile, p.environment.current_profile);
  EXPECT_NE(WriteResolvedYaml(ScenarioParams{}).find("  current_profile: []  # m, m/s\n"), std::string::npos);
}

TEST(CurrentProfileScenario, BadRowsAreRefusedWithTheirLine) {
  const std::string shape = BuildError("environment:\n  current_profile:\n    - [0, 0.1, 0]\n");
  EXPECT_NE(shape.find("p.yaml:3:7: environment.current_profile[0] = [0, 0.1, 0]: a sequence of 4 numbers"),
            std::string::npos)
      << shape;
  const std::string order =
      BuildError("environment:\n  current_profile:\n    - [0, 0.1, 0, 0]\n    - [-1, 0.1, 0, 0]\n");
  EXPECT_NE(
      order.find("p.yaml:4:8: environment.current_profile[1][0] = -1: must be > the height of the row before (0 m)"),
      std::string::npos)
      << order;
  const std::string fast = BuildError("environment:\n  current_profile: [[0, 0.1, 0, -12]]\n");
  EXPECT_NE(fast.find("environment.current_profile[0][3] = -12: must be in [-10, 10] m/s"), std::string::npos) << fast;
  EXPECT_NE(BuildError("environment:\n  current_profile: [[.nan, 0.1, 0, 0]]\n").find("a finite number"),
            std::string::npos);
  EXPECT_NE(BuildError("environment:\n  current_profile: 3\n").find("a sequence of rows of 4 numbers"),
            std::string::npos);
}

}  // namespace
}  // namespace swan

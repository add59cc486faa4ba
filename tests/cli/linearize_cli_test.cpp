// `swan linearize`: the report of a good request, and nothing written for bad input or no trim.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_runner.hpp"

namespace swan {
namespace {

using testing::FreshTempPath;
using testing::ReadFile;
using testing::RunSwan;
using testing::SourcePath;

const std::string kScenario = SourcePath("scenarios/paper/fig8_dock_plus90.yaml").string();

TEST(LinearizeCli, WritesTheTrimMatricesAndModes) {
  const auto dir = FreshTempPath("linearize", "ok");
  const auto r = RunSwan("linearize " + kScenario + " --speed 1 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadFile(dir / "linearization.json"));
  EXPECT_NEAR(j["trim"]["thrust"].get<double>(), 25.0, 1e-9);  // d2x U²
  EXPECT_NEAR(j["trim"]["pitch_deg"].get<double>(), 0.0, 1e-9);
  ASSERT_EQ(j["state_names"].size(), 11u);
  ASSERT_EQ(j["A"].size(), 11u);
  ASSERT_EQ(j["B"][0].size(), 4u);
  EXPECT_EQ(j["state_names"][4], "q");
  EXPECT_EQ(j["input_names"][1], "delta_r");
  EXPECT_NEAR(j["B"][4][1].get<double>() * 14.8, 15.0, 1e-6);  // |PG|·T per J
  EXPECT_EQ(j["modes"].size(), 11u);
  EXPECT_TRUE(j["step_study"].contains("change_A_half"));
  // The scenario's default gains give the pole-placement polynomial s³ + 2.07 s² + 1.78 s + 0.49 (× 15/14.8).
  const auto& p = j["attitude_loops"]["heading"]["characteristic_pure_derivative"];
  EXPECT_NEAR(p[3].get<double>(), 15.0 / 14.8 * 0.49, 1e-6);
  std::filesystem::remove_all(dir);
}

TEST(LinearizeCli, BadInputExitsTwoAndWritesNothing) {
  const auto dir = FreshTempPath("linearize", "bad");
  auto r = RunSwan("linearize " + kScenario + " --speed 1 --set vehicle.mass=-3 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("vehicle.mass"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fig8_dock_plus90.yaml"), std::string::npos) << r.err;
  r = RunSwan("linearize " + kScenario + " --speed -1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  r = RunSwan("linearize " + kScenario + " --out " + dir.string());  // --speed is required
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(LinearizeCli, NoTrimExitsNonzeroWithTheReasonAndWritesNothing) {
  const auto dir = FreshTempPath("linearize", "notrim");
  // The low branch folds at about 3° of climb at 1 m/s (math.md §7.1).
  auto r = RunSwan("linearize " + kScenario + " --speed 1 --climb 5 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("fold"), std::string::npos) << r.err;
  // The high branch at 1 m/s holds at most about 7.1° of climb with δd within 25°.
  r = RunSwan("linearize " + kScenario + " --speed 1 --climb 10 --branch high --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("delta_d"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(LinearizeCli, HoverWritesTheHoverTrimAndItsFreeVariables) {
  const auto dir = FreshTempPath("linearize", "hover");
  const auto r =
      RunSwan("linearize " + kScenario + " --hover --current 0.1,0,-0.1 --into-current --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadFile(dir / "linearization.json"));
  const auto& t = j["trim"];
  EXPECT_EQ(t["kind"], "hover");
  EXPECT_EQ(t["heading_mode"], "into_current");
  EXPECT_NEAR(t["heading_deg"].get<double>(), -135.0, 1e-9);  // atan2(c_z, -c_x)
  ASSERT_EQ(t["free_variables"].size(), 6u);
  EXPECT_EQ(t["free_variables"][5], "roll_torque");
  EXPECT_NEAR(t["thrust"].get<double>(), 25.0 * 0.02, 1e-9);  // d2x |c|²
  EXPECT_NEAR(t["max_roll_torque"].get<double>(), 0.05 * 64.0, 1e-12);
  ASSERT_EQ(j["A"].size(), 11u);
  EXPECT_EQ(j["modes"].size(), 11u);
  EXPECT_FALSE(j.contains("attitude_loops"));
  std::filesystem::remove_all(dir);
}

TEST(LinearizeCli, HoverBadInputExitsTwoNamingTheOptionAndWritesNothing) {
  const auto dir = FreshTempPath("linearize", "hoverbad");
  const std::string base = "linearize " + kScenario + " --out " + dir.string() + " ";
  auto r = RunSwan(base + "--hover --current 0.1,0");  // three components
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--current"), std::string::npos) << r.err;
  r = RunSwan(base + "--hover --current 20,0,0");  // each in [-10, 10] m/s
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("20"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("10"), std::string::npos) << r.err;
  r = RunSwan(base + "--hover --heading 400");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--heading"), std::string::npos) << r.err;
  r = RunSwan(base + "--hover --heading 10 --into-current");
  EXPECT_EQ(r.exit_code, 2);
  r = RunSwan(base + "--hover --speed 1");
  EXPECT_EQ(r.exit_code, 2);
  r = RunSwan(base + "--current 0.1,0,0");  // needs --hover
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(LinearizeCli, HoverWithoutATrimExitsOneWithTheReason) {
  const auto dir = FreshTempPath("linearize", "hovernotrim");
  // 0.1 m/s across the hull at a preset heading: no side force without a yaw moment.
  const auto r = RunSwan("linearize " + kScenario + " --hover --current 0,0,0.1 --heading 0 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("heading 0 deg"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace swan

// `swan margins` through the real binary: margins.json of the servo loops, --set reaching the loop,
// and bad input refused with exit 2 and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_runner.hpp"
#include "support/test_outputs.hpp"

namespace fs = std::filesystem;
using swan::testing::ReadFile;
using swan::testing::RunSwan;

namespace {

fs::path Source(const std::string& rel) { return swan::testing::SourcePath(rel); }
fs::path FreshDir(const std::string& name) { return swan::testing::FreshTempPath("swan_margins_cli", name); }

/// `swan margins SCENARIO ARGS`.
swan::testing::CliResult Margins(const std::string& args) {
  std::string line = "margins ";
  line += Source("scenarios/paper/fig4_sine_comp.yaml").string();
  line += " ";
  line += args;
  return RunSwan(line);
}

TEST(MarginsCli, WritesOneEntryPerLoopWithEveryKey) {
  const fs::path out = FreshDir("good");
  const auto r = Margins("--out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("drive1_servo"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "margins.json"));
  // Six servo loops, then heading and pitch (with and without the one-sample delay) at the three
  // default speeds of --speeds, then speed and roll (with and without the delay) at the same speeds.
  ASSERT_EQ(j["loops"].size(), 6u + 12u + 12u);
  for (const char* key :
       {"name", "broken_at", "sample_time_s", "delay_samples", "gain_margin_db", "absent", "phase_margin_deg",
        "delay_margin_s", "delay_margin_samples", "crossover_rad_s", "crossover_hz", "closed_loop_stable"}) {
    EXPECT_TRUE(j["loops"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["loops"][0]["absent"][0], "lower_gain_margin_db");  // stable: no lower gain margin
  EXPECT_EQ(j["loops"][0]["name"], "drive1_servo");
  EXPECT_EQ(j["loops"][4]["name"], "drive3_servo");
  EXPECT_TRUE(j["loops"][0]["closed_loop_stable"].get<bool>());
  EXPECT_GT(j["loops"][0]["phase_margin_deg"].get<double>(), 20.0);
  EXPECT_EQ(j["loops"][6]["name"], "heading_U0.3");
  EXPECT_EQ(j["loops"][17]["name"], "pitch_U2_delay1");
  EXPECT_EQ(j["loops"][18]["name"], "speed_U0.3");
  EXPECT_EQ(j["loops"][29]["name"], "roll_U2_delay1");
  swan::testing::RemoveUnlessKept(out);
}

TEST(MarginsCli, ThePaperAttitudeGainsAreFlaggedAtTheSpeedsAsked) {
  const fs::path out = FreshDir("paper_attitude");
  std::string sets;
  for (const char* axis : {"heading", "pitch"}) {
    for (const char* kv : {"t1=0.02", "t2=0.06", "k_y=10"})
      sets += std::string(" --set controller.attitude.") + axis + "." + kv;
  }
  const auto r = Margins("--out " + out.string() + " --speeds 1.5" + sets);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "margins.json"));
  ASSERT_EQ(j["loops"].size(), 6u + 4u + 4u);  // servo, heading/pitch, speed/roll at 1.5 m/s
  EXPECT_EQ(j["loops"][6]["name"], "heading_U1.5");
  for (std::size_t k = 6; k < 10; ++k) EXPECT_FALSE(j["loops"][k]["closed_loop_stable"].get<bool>()) << k;
  // The attitude gains do not reach the speed and roll loops.
  for (std::size_t k = 10; k < 14; ++k) EXPECT_TRUE(j["loops"][k]["closed_loop_stable"].get<bool>()) << k;
  swan::testing::RemoveUnlessKept(out);
}

TEST(MarginsCli, AnOverrideReachesTheLoopAndAnUnstableOneIsFlagged) {
  const fs::path out = FreshDir("p_only");
  const auto r = Margins("--out " + out.string() + " --set controller.servo.t_d=0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("CLOSED LOOP UNSTABLE"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "margins.json"));
  EXPECT_FALSE(j["loops"][0]["closed_loop_stable"].get<bool>());
  swan::testing::RemoveUnlessKept(out);
}

TEST(MarginsCli, ABadKeyOrValueExitsTwoAndWritesNothing) {
  const fs::path out = FreshDir("bad");
  const auto key = Margins("--out " + out.string() + " --set controller.servo.k_z=1");
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_NE(key.err.find("controller.servo.k_z"), std::string::npos) << key.err;
  EXPECT_NE(key.err.find("fig4_sine_comp.yaml"), std::string::npos) << key.err;
  EXPECT_FALSE(fs::exists(out));
  const auto value = Margins("--out " + out.string() + " --set controller.servo.k_y=-5");
  EXPECT_EQ(value.exit_code, 2);
  EXPECT_NE(value.err.find("controller.servo.k_y"), std::string::npos) << value.err;
  EXPECT_NE(value.err.find("-5"), std::string::npos) << value.err;
  EXPECT_FALSE(fs::exists(out));
  const auto missing = RunSwan("margins " + (out / "none.yaml").string() + " --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

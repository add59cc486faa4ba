// `swan tune` through the real binary: tuned_gains.yaml and tune.json written, the fragment
// accepted by `swan margins`, unmet targets exit 1 with the reason (files written), bad input exits
// 2 with nothing written.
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

fs::path FreshDir(const std::string& name) { return swan::testing::FreshTempPath("swan_tune_cli", name); }

swan::testing::CliResult Tune(const std::string& args) { return RunSwan("tune preset:fig11_path " + args); }

TEST(TuneCli, WritesTheGainsAndTheMarginsAndMeetsTheDefaultTargets) {
  const fs::path out = FreshDir("good");
  const auto r = Tune("--out " + out.string() + " --speeds 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string yaml = ReadFile(out / "tuned_gains.yaml");
  EXPECT_NE(yaml.find("controller:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("heading: {t1: "), std::string::npos) << yaml;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "tune.json"));
  EXPECT_TRUE(j["met"].get<bool>());
  EXPECT_EQ(j["targets"]["phase_margin_min_deg"], 45.0);
  for (const char* axis : {"heading", "pitch"}) {
    ASSERT_EQ(j[axis]["speeds"].size(), 1u);
    EXPECT_GE(j[axis]["speeds"][0]["after"]["phase_margin_deg"].get<double>(), 45.0) << axis;
    EXPECT_TRUE(j[axis]["speeds"][0].contains("before")) << axis;
    EXPECT_TRUE(j[axis]["met"]["phase_margin"].get<bool>()) << axis;
  }
  ASSERT_EQ(j["overrides"].size(), 9u);  // t1, t2, k_y, t_f of both blocks and schedule_max
  // At 1 m/s the trim thrust is the design thrust: the fitted cap raises nothing, the scenario's stays.
  EXPECT_EQ(j["schedule"]["schedule_max"].get<double>(), j["schedule"]["schedule_max_before"].get<double>());
  // The fragment is a scenario the loader accepts.
  const fs::path margins = FreshDir("margins_of_fragment");
  const auto m = RunSwan("margins " + (out / "tuned_gains.yaml").string() + " --out " + margins.string());
  EXPECT_EQ(m.exit_code, 0) << m.err;
  swan::testing::RemoveUnlessKept(out);
  swan::testing::RemoveUnlessKept(margins);
}

TEST(TuneCli, AnUnmetTargetExitsOneWithTheReasonAndStillWrites) {
  const fs::path out = FreshDir("unmet");
  const auto r = Tune("--out " + out.string() + " --speeds 1 --pm 89");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("phase margin"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "tune.json"));
  EXPECT_FALSE(j["met"].get<bool>());
  EXPECT_FALSE(j["heading"]["met"]["phase_margin"].get<bool>());
  EXPECT_FALSE(j["heading"]["unmet"].empty());
  EXPECT_TRUE(fs::exists(out / "tuned_gains.yaml"));
  swan::testing::RemoveUnlessKept(out);
}

TEST(TuneCli, BadInputExitsTwoWithTheKeyAndWritesNothing) {
  const fs::path out = FreshDir("bad");
  const auto key = Tune("--out " + out.string() + " --set controller.attitude.heading.t9=1");
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_NE(key.err.find("controller.attitude.heading.t9"), std::string::npos) << key.err;
  EXPECT_FALSE(fs::exists(out));
  const auto value = Tune("--out " + out.string() + " --set controller.attitude.pitch.k_y=-1");
  EXPECT_EQ(value.exit_code, 2);
  EXPECT_NE(value.err.find("controller.attitude.pitch.k_y"), std::string::npos) << value.err;
  EXPECT_FALSE(fs::exists(out));
  const auto option = Tune("--out " + out.string() + " --pm 120");
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_NE(option.err.find("--pm"), std::string::npos) << option.err;
  EXPECT_FALSE(fs::exists(out));
  const auto nominal = Tune("--out " + out.string() + " --speeds 0.3,2");
  EXPECT_EQ(nominal.exit_code, 2);
  EXPECT_NE(nominal.err.find("--nominal"), std::string::npos) << nominal.err;
  EXPECT_FALSE(fs::exists(out));
  const auto floor = Tune("--out " + out.string() + " --wc-keep 5");
  EXPECT_EQ(floor.exit_code, 2);
  EXPECT_NE(floor.err.find("--wc-keep"), std::string::npos) << floor.err;
  EXPECT_FALSE(fs::exists(out));
  const auto schedule = Tune("--out " + out.string() + " --schedule fast");
  EXPECT_EQ(schedule.exit_code, 2);
  EXPECT_NE(schedule.err.find("fast"), std::string::npos) << schedule.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

namespace {

TEST(TuneCli, ServoWritesTheServoFragmentAndItsMarginsPerDrive) {
  const fs::path out = FreshDir("servo");
  const auto r = Tune("--out " + out.string() + " --speeds 1 --servo");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string yaml = ReadFile(out / "tuned_gains.yaml");
  EXPECT_NE(yaml.find("  attitude:\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  servo: {k_y: "), std::string::npos) << yaml;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "tune.json"));
  EXPECT_TRUE(j["met"].get<bool>());
  const nlohmann::json& s = j["servo"];
  EXPECT_TRUE(s["met"].get<bool>());
  EXPECT_FALSE(s["gains_kept"].get<bool>());
  EXPECT_EQ(s["gains_before"]["k_y"].get<double>(), 400.0);
  ASSERT_EQ(s["drives"].size(), 3u);
  for (const nlohmann::json& d : s["drives"]) {
    EXPECT_LT(d["before"]["phase_margin_deg"].get<double>(), 45.0);
    EXPECT_GE(d["after"]["phase_margin_deg"].get<double>(), 45.0);
    EXPECT_GE(d["after"]["gain_margin_db"].get<double>(), 6.0);
    EXPECT_GE(d["after"]["delay_margin_samples"].get<double>(), 2.0);
  }
  EXPECT_EQ(j["overrides"].size(), 12u);  // the attitude's nine and the servo's k_y, t_d, t_i
  // The fragment, with the servo, is a scenario the loader accepts, and its servo rows meet the targets.
  const fs::path margins = FreshDir("margins_of_servo_fragment");
  const auto m = RunSwan("margins " + (out / "tuned_gains.yaml").string() + " --out " + margins.string());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const nlohmann::json mj = nlohmann::json::parse(ReadFile(margins / "margins.json"));
  int rows = 0;
  for (const nlohmann::json& l : mj["loops"]) {
    if (l["name"].get<std::string>().find("_servo_delay1") == std::string::npos) continue;
    ++rows;
    EXPECT_GE(l["phase_margin_deg"].get<double>(), 45.0) << l["name"];
  }
  EXPECT_EQ(rows, 3);
  swan::testing::RemoveUnlessKept(out);
  swan::testing::RemoveUnlessKept(margins);
}

TEST(TuneCli, ServoBadInputExitsTwoNamingTheOptionAndWritesNothing) {
  const fs::path out = FreshDir("servo_bad");
  for (const char* bad : {"--servo-pm 95", "--servo-gm -1", "--servo-dm 2000", "--servo-wc-keep 5"}) {
    const auto r = Tune("--out " + out.string() + " --servo " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  const auto unmet = Tune("--out " + out.string() + " --speeds 1 --servo --servo-pm 89 --servo-gm 40");
  EXPECT_EQ(unmet.exit_code, 1) << unmet.err;
  EXPECT_NE(unmet.err.find("servo target not met: drive1_servo_delay1"), std::string::npos) << unmet.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "tune.json"));
  EXPECT_FALSE(j["met"].get<bool>());
  EXPECT_FALSE(j["servo"]["met"].get<bool>());
  swan::testing::RemoveUnlessKept(out);
}

}  // namespace

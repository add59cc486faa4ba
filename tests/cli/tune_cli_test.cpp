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

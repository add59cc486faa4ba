// `swan bench`: the timing table and its JSON, bad input, and the --accuracy exit code.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_runner.hpp"

namespace swan {
namespace {

namespace fs = std::filesystem;
using swan::testing::ReadFile;
using swan::testing::RunSwan;

fs::path TempJson(const char* name) {
  return fs::temp_directory_path() / (std::string("swan_bench_") + name + "_" + std::to_string(::getpid()) + ".json");
}

TEST(BenchCli, ReportsEveryRunAndWritesTheSameAsJson) {
  const fs::path json = TempJson("two");
  const auto r =
      RunSwan("bench --repeat 3 --mission fig4_sine_comp --mission open_loop_120s --set simulation.duration=4 --json " +
              json.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fig4_sine_comp"), std::string::npos);
  EXPECT_NE(r.out.find("open_loop_120s"), std::string::npos);
  const auto j = nlohmann::json::parse(ReadFile(json));
  fs::remove(json);
  ASSERT_EQ(j["missions"].size(), 2u);
  EXPECT_EQ(j["repeat"], 3);
  EXPECT_FALSE(j["machine"]["cpu"].get<std::string>().empty());
  for (const auto& m : j["missions"]) {
    EXPECT_DOUBLE_EQ(m["sim_time_s"].get<double>(), 4.0);  // the --set reached every mission
    EXPECT_EQ(m["plant_steps"].get<long>(), 4000);         // 4 s at the default 1 ms step
    EXPECT_EQ(m["servo_ticks"].get<long>(), 4000);
    EXPECT_EQ(m["vehicle_ticks"].get<long>(), 400);
    for (const char* k : {"wall_time_s", "real_time_factor", "plant_steps_per_s", "controller_ticks_per_s"}) {
      const double lo = m[k]["min"], med = m[k]["median"], hi = m[k]["max"];
      EXPECT_GT(lo, 0.0) << k;
      EXPECT_LE(lo, med) << k;
      EXPECT_LE(med, hi) << k;
    }
    // Real-time factor = simulated s / wall s per run, so with an odd number of runs the median
    // factor is exactly 4 s over the median wall time (the same for steps/s).
    const double wall = m["wall_time_s"]["median"];
    EXPECT_NEAR(m["real_time_factor"]["median"].get<double>() * wall, 4.0, 1e-6);
    EXPECT_NEAR(m["plant_steps_per_s"]["median"].get<double>() * wall, 4000.0, 1e-3);
  }
}

TEST(BenchCli, AnUnknownMissionIsBadInputAndRunsNothing) {
  const fs::path json = TempJson("bad");
  const auto r = RunSwan("bench --mission no_such_mission --json " + json.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_mission"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fig8_dock_plus90"), std::string::npos) << "the presets are listed: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(json));
}

TEST(BenchCli, ABadOverrideIsBadInput) {
  const auto r = RunSwan("bench --mission fig4_sine_comp --set simulation.dt=-1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.dt"), std::string::npos) << r.err;
}

TEST(BenchCli, AccuracyAgreesForTheFig4Experiment) {
  const fs::path json = TempJson("acc");
  const auto r = RunSwan("bench --repeat 1 --mission fig4_sine_comp --accuracy --json " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(ReadFile(json));
  fs::remove(json);
  const auto& a = j["missions"][0]["accuracy"];
  EXPECT_TRUE(a["ok"].get<bool>());
  EXPECT_EQ(a["factor"], 10);
  EXPECT_GE(a["metrics"].size(), 10u);
  for (const auto& m : a["metrics"]) {
    EXPECT_LE(std::abs(m["value"].get<double>() - m["reference"].get<double>()), m["allowed"].get<double>())
        << m["name"];
  }
}

// The exit code is 1 when a metric differs. The paper missions all agree now, so the deviation is
// made on purpose: a current varying at random is drawn once per plant step, and the run at dt/10
// meets another realisation of it, which carries the vehicle elsewhere.
TEST(BenchCli, AccuracyDeviationExitsOne) {
  const auto r = RunSwan(
      "bench --repeat 1 --mission fig4_sine_comp --accuracy --set 'environment.current_sigma=[0.05,0.05,0.05]'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("final_z_m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("DIFFERS"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace swan

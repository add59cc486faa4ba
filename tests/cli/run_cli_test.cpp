// `swan run` / `swan validate` through the real binary: outputs, exit codes, the bad-input corpus
// of tests/config/bad/ and the good scenarios.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_runner.hpp"
#include "support/test_outputs.hpp"

namespace fs = std::filesystem;
using swan::testing::ReadFile;
using swan::testing::RunSwan;

namespace {

fs::path Source(const std::string& rel) { return swan::testing::SourcePath(rel); }

fs::path FreshDir(const std::string& name) { return swan::testing::FreshTempPath("swan_run_cli", name); }

TEST(RunCli, WritesTheThreeOutputsWithTheRequiredColumns) {
  const fs::path out = FreshDir("outputs");
  const auto r = RunSwan("run " + Source("scenarios/paper/fig4_sine_comp.yaml").string() + " --out " + out.string() +
                         " --set simulation.duration=3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "telemetry.csv"));
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "scenario.resolved.yaml"));
  std::ifstream csv(out / "telemetry.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"t",          "x",       "y",          "z",           "u",           "v",          "w",
                          "p",          "q",       "r",          "heading",     "pitch",       "roll",       "thrust",
                          "prop_speed", "delta_d", "delta_r",    "delta_d_ref", "delta_r_ref", "duct_angle", "theta1",
                          "theta2",     "theta3",  "theta1_ref", "theta2_ref",  "theta3_ref"}) {
    const std::string padded = std::string(",").append(header).append(",");
    const std::string wanted = std::string(",").append(col).append(",");
    EXPECT_NE(padded.find(wanted), std::string::npos) << col;
  }
  const auto j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(j["scenario"], "fig4_sine_comp");
  EXPECT_EQ(j["status"], "finished");
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 3.0, 1e-9);
  EXPECT_TRUE(j["metrics"].contains("axis_error_max_deg"));
  EXPECT_EQ(j["metrics"]["axis_error_max_deg"]["unit"], "deg");
  swan::testing::RemoveUnlessKept(out);
}

TEST(RunCli, TheResolvedScenarioReproducesTheTelemetryBitForBit) {
  const fs::path a = FreshDir("first"), b = FreshDir("second");
  ASSERT_EQ(RunSwan("run " + Source("scenarios/paper/wobble_duct.yaml").string() + " --out " + a.string() +
                    " --set simulation.duration=4 --set controller.servo.k_y=350")
                .exit_code,
            0);
  ASSERT_EQ(RunSwan("run " + (a / "scenario.resolved.yaml").string() + " --out " + b.string()).exit_code, 0);
  const std::string ta = ReadFile(a / "telemetry.csv"), tb = ReadFile(b / "telemetry.csv");
  EXPECT_GT(ta.size(), 1000u);
  EXPECT_EQ(ta, tb);
  swan::testing::RemoveUnlessKept(a);
  swan::testing::RemoveUnlessKept(b);
}

TEST(RunCli, AFailedCriterionExitsOneAndStillWritesTheOutputs) {
  const fs::path out = FreshDir("criterion");
  const auto r = RunSwan("run " + Source("scenarios/paper/fig4_sine_comp.yaml").string() + " --out " + out.string() +
                         " --set simulation.duration=3 --set criteria.axis_error_max_deg=0.001");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("criterion not met: axis_error_max_deg"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  swan::testing::RemoveUnlessKept(out);
}

TEST(RunCli, AnUnknownOverrideIsRefusedWithExitTwoAndNothingWritten) {
  const fs::path out = FreshDir("override");
  const auto r = RunSwan("run " + Source("scenarios/paper/fig4_sine_comp.yaml").string() + " --out " + out.string() +
                         " --set vehicle.mas=85");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("vehicle.mas"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'vehicle.mass'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunCli, AModelLevelViolationNamesTheLineOfItsKey) {
  const fs::path file = FreshDir("model_line.yaml");
  std::ofstream(file) << "name: t\nwrist:\n  alpha1_deg: 45\n  tilt_max_deg: 44.5\n";
  const auto r = RunSwan("validate " + file.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(file.string() + ":4:17: wrist.tilt_max_deg = 44.5"), std::string::npos) << r.err;
  fs::remove(file);
}

// The bad-input corpus: every file must be refused with exit 2, a message that names the file and
// what is wrong, and no output directory.
const std::map<std::string, std::string> kExpected = {
    {"alpha1_too_small", "wrist.tilt_max_deg"},
    {"alpha1_zero", ":2:15: wrist.alpha1_deg = 0"},
    {"alpha2_unusable", "wrist.alpha2_deg = 30"},
    {"bad_indent", ":3:7: YAML syntax error"},
    {"binary_garbage", "not a text file"},
    {"bool_misspelled", "simulation.stop_when_complete = yes please: true or false"},
    {"branch_zero", "wrist.branch = 0"},
    {"current_profile_not_increasing",
     ":5:8: environment.current_profile[1][0] = -12: must be > the height of the row before"},
    {"dock_policy_free_heading", ":6:27: mission.dock.final_heading_policy = into_current: applies to a preset final"},
    {"dock_policy_unknown",
     ":5:27: mission.dock.final_heading_policy = sideways: one of: exact, into_current, attempt"},
    {"dock_spiral_climb_steep", ":5:23: mission.dock.spiral_climb_deg = 75: in [1, 60] deg"},
    {"dock_spiral_radius_zero", ":5:20: mission.dock.spiral_radius = 0: in (0, 1e+05] m"},
    {"dock_unreachable_climb", "mission.path"},
    {"dt_negative", "simulation.dt = -0.001"},
    {"dt_zero", ":2:7: simulation.dt = 0"},
    {"duplicate_key", "duplicate key"},
    {"duration_zero", "simulation.duration = 0"},
    {"empty_file", "file is empty"},
    {"fault_motor_out_of_range", ":3:16: drives.fault_motor = 4"},
    {"heading_out_of_range", "initial.heading_deg = 720"},
    {"inertia_negative", "vehicle.inertia[1] = -10"},
    {"inertia_scalar", "vehicle.inertia = 10: a sequence of 3 numbers"},
    {"inertia_wrong_length", "a sequence of 3 numbers"},
    {"integrator_unknown", "one of: rk4, rk2, semi_implicit_euler"},
    {"limit_unknown", "wrist.limit = sphere: one of: cone, box"},
    {"mass_huge", ":2:9: vehicle.mass = 1e300"},
    {"mass_inf", "vehicle.mass = .inf"},
    {"mass_nan", "vehicle.mass = .nan"},
    {"mass_string", "vehicle.mass = heavy: a number"},
    {"mission_type_unknown", "mission.type = teleport"},
    {"negative_mass", ":2:9: vehicle.mass = -3: in (0, 1e+06] kg"},
    {"null_value", "vehicle.mass: missing value"},
    {"only_comment", "file is empty"},
    {"pitch_out_of_range", "initial.pitch_deg = 95"},
    {"png_header", "not a text file"},
    {"rate_not_multiple", ":2:17: simulation.vehicle_rate = 300"},
    {"record_rate_zero", "simulation.record_rate = 0"},
    {"servo_gain_negative", "controller.servo.k_y = -400"},
    {"sensor_latency_fraction", ":5:14: sensors.fix.latency = 0.005: a whole number of vehicle periods (1/100 s)"},
    {"sensor_noise_negative", ":5:21: sensors.ahrs.roll_noise_deg = -0.5: in [0, 90] deg"},
    {"sensor_profile_unknown", ":3:12: sensors.profile = perfect: one of: ideal, exact, mems_nav"},
    {"sensor_rate_above_vehicle", ":7:11: sensors.ahrs.rate = 200: at most simulation.vehicle_rate = 100 Hz"},
    {"several_errors", "3 problem(s)"},
    {"substeps_fraction", "an integer"},
    {"substeps_zero", "simulation.motor_substeps = 0"},
    {"syntax_error", "YAML syntax error"},
    {"tab_indent", "YAML syntax error"},
    {"tilt_beyond_workspace", ":2:17: wrist.tilt_max_deg = 50"},
    {"top_level_list", "the top level must be a mapping"},
    {"top_level_scalar", "the top level must be a mapping"},
    {"unknown_nested_key", "vehicle.mas = 80: unknown key; did you mean 'mass'?"},
    {"unknown_top_key", "did you mean 'vehicle'?"},
    {"voltage_zero", "drives.voltage_limit = 0"},
    {"wall_limit_negative", "simulation.wall_time_limit = -1"},
    {"waypoints_empty", ":4:13: mission.waypoints.points = []: mission.waypoints.points is empty"},
    {"zero_mass", "vehicle.mass = 0: in (0, 1e+06] kg"},
    // issue 18
    {"target_beyond_workspace", ":4:14: mission.dock.target[0] = 200000: in [-1e+05, 1e+05] m (range: workspace"},
    {"initial_position_far", ":2:17: initial.position[1] = -300000: in [-1e+05, 1e+05] m"},
    {"path_point_beyond_workspace",
     ":4:32: mission.path.points[1][2] = -150000: in [-1e+05, 1e+05] m (range: workspace"},
    {"helix_centre_far", ":6:16: mission.path.helix.centre[0] = 1000000"},
    {"helix_climb_huge", ":6:23: mission.path.helix.climb_per_turn = 1e7: in [-1e+05, 1e+05] m"},
    {"waypoint_far", ":6:10: mission.waypoints.points[1][0] = -250000"},
    {"gravity_huge", ":2:12: environment.gravity = 1000: in (0, 100] m/s^2 (range: gravity"},
    {"water_density_huge", ":2:18: environment.water_density = 5e3: in (0, 2000] kg/m^3 (range: density"},
    {"kt_huge", ":2:8: propeller.k_t = 50: in [0, 10] (range: screw charts"},
    {"surge_drag_huge", ":2:8: vehicle.d2x = 1e7: in [0, 1e+05] kg/m (range: drag"},
    {"drive_resistance_huge", ":2:15: drives.resistance = 1e5: in (0, 1000] ohm"},
    {"inductance_huge", ":2:15: drives.inductance = 100: in (0, 10] H"},
    {"gear_ratio_huge", ":2:15: drives.gear_ratio = 1e6: in (0, 10000]"},
    {"speed_gain_huge", ":3:9: controller.speed.kp = 1e9: in [0, 1e+06] N/(m/s) (range: gain"},
    {"level_gain_huge", ":3:23: controller.guidance.level_pitch_gain = -1e7: in [-1e+06, 1e+06]"},
    {"cruise_speed_huge", ":3:19: mission.dock.cruise_speed = 100: in (0, 50] m/s (range: speed"},
    {"thrust_max_huge", ":3:17: controller.speed.thrust_max = 1e6: in (0, 10000] N"},
    {"current_time_constant_huge", ":2:26: environment.current_time_constant = 1e10: in (0, 1e+09] s (range: time"},
    {"criterion_angle_huge", ":2:23: criteria.axis_error_max_deg = 720: in [0, 180] deg"},
    {"model_kq_huge", ":3:10: controller.model.k_q = 20: in (0, 10]"},
    {"current_profile_far", ":3:8: environment.current_profile[0][0] = -1000000"},
    {"nesting_flow_deep", ":2:26: nesting deeper than 16 levels of lists and mappings"},
    {"nesting_block_deep", ":17:33: nesting deeper than 16 levels of lists and mappings"},
    {"list_too_long", ":2:30013: a list longer than 10000 elements"},
    {"path_points_identical", ":4:13: mission.path.points = [[5, 0, 0], [5, 0, 0]]"},
    {"dock_target_at_start",
     ":7:13: mission.dock.target = [50, 20, -50]: mission.dock: the start point coincides with the target"},
    {"waypoint_climb_too_steep",
     ":6:9: mission.waypoints.points[1] = [22, 40, 0]: mission.waypoints: the leg to point 1 climbs"},
    {"path_backwards_along_x0",
     ":4:13: mission.path.points = [[0, 0, 0], [-50, 0, 0]]: mission.path: at s = 0.0 m the path's direction has an X0 "
     "component of -1,"},
    {"path_speed_too_fast", ":5:12: mission.path.speed = 10: mission.path.speed = 10.00 m/s exceeds the top speed"},
    {"dock_cruise_too_fast",
     ":4:19: mission.dock.cruise_speed = 8: mission.dock.cruise_speed = 8.00 m/s exceeds the top speed"},
    {"key_not_plain", ":1:3: (top level) = [a, b]: keys must be plain names"},
    {"duplicate_nested_key", ":4:3: drives.resistance = 0.5: duplicate key (first given at line 2)"},
    {"two_documents", ":3:1: only one YAML document is allowed"},
    {"alias_into_wrong_block", ":2:3: propeller.mass = 80: unknown key"},
    {"seed_overflow", ":2:9: environment.seed = 99999999999: an integer in [0, 2147483647]"},
    {"waypoint_wrong_arity", ":4:14: mission.waypoints.points[0] = [1, 2]: a sequence of 3 numbers"},
    // Issue 18, round 3: divisors of the controller's feed-forward just above zero, and paths whose
    // sampling would exceed the limit of points (a valid-looking file that allocated without bound).
    {"torque_constant_tiny", ":3:22: controller.model.torque_constant = 1e-300: in [1e-04, 10] N*m/A"},
    {"duct_drag_tiny", ":3:16: controller.model.duct_drag = 5e-324: in [1e-05, 1e+06]"},
    {"prop_kt_tiny", ":3:14: controller.vehicle_model.prop_kt = 1e-9: in [0.01, 10]"},
    {"surge_drag_model_tiny", ":3:10: controller.vehicle_model.d2x = 0.001: in [0.01, 1e+05] kg/m"},
    {"helix_too_many_samples",
     ":5:21: mission.path.sample_spacing = 0.01: mission.path: sampled every sample_spacing = 0.01 m it has 6.28e+09 "
     "points, more than the limit of 1000000"},
    {"path_too_many_samples",
     ":4:21: mission.path.sample_spacing = 0.01: mission.path: sampled every sample_spacing = 0.01 m it has 2e+07 "
     "points, more than the limit of 1000000"},
};

TEST(ConfigCorpus, EveryBadFileIsRefusedWithExitTwoAClearMessageAndNoOutput) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(Source("tests/config/bad"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(name);
    auto it = kExpected.find(name);
    ASSERT_NE(it, kExpected.end()) << "add the expected message of " << name << " to kExpected";
    const fs::path out = FreshDir("bad_" + name);
    const auto r = RunSwan("run " + entry.path().string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_EQ(r.err.rfind(entry.path().string(), 0), 0u) << "message must start with the file: " << r.err;
    EXPECT_NE(r.err.find(it->second), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nothing was run or written"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_EQ(files, static_cast<int>(kExpected.size()));
  EXPECT_GE(files, 80);
}

TEST(ConfigCorpus, EveryShippedScenarioValidates) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(Source("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    // Sweep specs (scenarios/studies/*.sweep.yaml) are not scenarios; tests/python/test_sweep.py
    // loads each of them as a sweep spec.
    if (entry.path().filename().string().ends_with(".sweep.yaml")) continue;
    ++files;
    const auto r = RunSwan("validate " + entry.path().string());
    EXPECT_EQ(r.exit_code, 0) << entry.path() << ": " << r.err;
  }
  EXPECT_GE(files, 13);
}

}  // namespace

namespace {

TEST(ScenarioDocs, DocsScenarioMdListsEveryKeyExactlyAsTheCodeDeclaresIt) {
  // docs/scenario.md embeds the output of `swan scenario-keys`; regenerate it when keys change:
  //   scripts/gen_scenario_doc.sh
  const auto r = RunSwan("scenario-keys");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_GT(r.out.size(), 2000u);
  const std::string doc = ReadFile(Source("docs/scenario.md"));
  EXPECT_NE(doc.find(r.out), std::string::npos) << "docs/scenario.md is out of date: run scripts/gen_scenario_doc.sh";
  const auto ranges = RunSwan("scenario-keys --ranges");
  ASSERT_EQ(ranges.exit_code, 0);
  EXPECT_NE(ranges.out.find("| workspace |"), std::string::npos) << ranges.out;
  EXPECT_NE(doc.find(ranges.out), std::string::npos)
      << "docs/scenario.md is out of date (shared ranges): run scripts/gen_scenario_doc.sh";
  for (const char* key : {"vehicle.mass", "wrist.alpha1_deg", "drives.coulomb_friction", "controller.servo.k_y",
                          "mission.dock.final_heading_deg", "simulation.dt", "criteria.axis_error_max_deg"}) {
    EXPECT_NE(r.out.find(std::string("`") + key + "`"), std::string::npos) << key;
  }
}

}  // namespace

TEST(RunCli, APresetRunsLikeItsFileAndAnUnknownOneListsTheNames) {
  const fs::path a = FreshDir("preset"), b = FreshDir("preset_file");
  const auto r = RunSwan("run preset:fig4_sine_comp --out " + a.string() + " --set simulation.duration=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("status: finished"), std::string::npos) << r.out;
  ASSERT_EQ(RunSwan("run " + Source("scenarios/paper/fig4_sine_comp.yaml").string() + " --out " + b.string() +
                    " --set simulation.duration=2")
                .exit_code,
            0);
  EXPECT_EQ(ReadFile(a / "telemetry.csv"), ReadFile(b / "telemetry.csv"));
  const fs::path c = FreshDir("preset_unknown");
  const auto bad = RunSwan("run preset:fig4_nope --out " + c.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("preset:fig4_nope: no built-in preset"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("fig4_sine_comp"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(c));
  EXPECT_EQ(RunSwan("validate preset:fig8_dock_plus90").exit_code, 0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(RunCli, AMistypedSubcommandIsNamedWithTheNearestOne) {
  const auto r = RunSwan("rnu scenarios/paper/fig4_sine_comp.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'rnu'; did you mean 'run'?"), std::string::npos) << r.err;
  const auto w = RunSwan("wrist kf 1 2 3");
  EXPECT_EQ(w.exit_code, 2);
  EXPECT_NE(w.err.find("swan wrist: unknown subcommand 'kf'; did you mean 'fk'?"), std::string::npos) << w.err;
  const auto far = RunSwan("zzzzzz");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  EXPECT_NE(far.err.find("one of: run"), std::string::npos) << far.err;
}

TEST(RunCli, VersionAndTheOutDefaultAreInTheHelp) {
  const auto v = RunSwan("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out, std::string("swan ") + SWAN_VERSION + "\n");
  const auto h = RunSwan("run --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--out TEXT=out"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("preset:NAME"), std::string::npos) << h.out;
}

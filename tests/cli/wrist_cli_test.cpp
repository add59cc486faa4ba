// `swan wrist ik|fk|map` through the real binary: fields, agreement with the library, round trip,
// bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/cli_runner.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {
namespace {

using nlohmann::json;
using testing::RunSwan;

json ParseOut(const testing::CliResult& r) { return json::parse(r.out); }

std::string ThetaArgs(const json& theta_deg) {
  std::ostringstream os;
  os.precision(17);
  os << "-- " << theta_deg[0].get<double>() << " " << theta_deg[1].get<double>() << " " << theta_deg[2].get<double>();
  return os.str();
}

TEST(WristCli, IkPrintsOneJsonObjectThatAgreesWithTheLibrary) {
  const auto r = RunSwan("wrist ik --delta-d 10 --delta-r 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = ParseOut(r);
  for (const char* key :
       {"theta_deg", "q_deg", "tilt_deg", "azimuth_deg", "serial", "parallel", "inv_cond", "status"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "ok");
  const WristModel m = WristModel::Build(WristParams{});
  const Deflection d{DegToRad(10), DegToRad(5)};
  const IkResult ik = SolveThrustIk(m, d, 0.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["theta_deg"][static_cast<std::size_t>(i)].get<double>(), RadToDeg(ik.theta[i]), 1e-9);
    EXPECT_NEAR(j["q_deg"][static_cast<std::size_t>(i)].get<double>(), RadToDeg(ik.theta[i] - m.theta_home()[i]), 1e-9);
  }
  const TiltAzimuth ta = ToTiltAzimuth(d);
  EXPECT_NEAR(j["tilt_deg"].get<double>(), RadToDeg(ta.tilt), 1e-9);
  EXPECT_NEAR(j["azimuth_deg"].get<double>(), RadToDeg(ta.azimuth), 1e-9);
  const SingularityMeasures s = CalcSingularity(m, ik.theta, TiltTorsion(ta.azimuth, ta.tilt, 0.0));
  EXPECT_NEAR(j["inv_cond"].get<double>(), s.inv_cond, 1e-12);
  EXPECT_NEAR(j["serial"].get<double>(), s.serial, 1e-12);
  EXPECT_NEAR(j["parallel"].get<double>(), s.parallel, 1e-12);
}

TEST(WristCli, FkOfIkRoundTripsThroughTheCli) {
  const auto ik = RunSwan("wrist ik --delta-d=-12.5 --delta-r 20 --duct 400");
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  const json ji = ParseOut(ik);
  const auto fk = RunSwan("wrist fk " + ThetaArgs(ji["theta_deg"]));
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const json jf = ParseOut(fk);
  EXPECT_EQ(jf["status"], "ok");
  EXPECT_NEAR(jf["delta_d_deg"].get<double>(), -12.5, 1e-7);
  EXPECT_NEAR(jf["delta_r_deg"].get<double>(), 20.0, 1e-7);
  EXPECT_NEAR(jf["duct_deg"].get<double>(), 400.0, 1e-7);  // multi-turn
  EXPECT_LT(jf["residual"].get<double>(), 1e-12);
  EXPECT_TRUE(jf.contains("iterations"));
}

TEST(WristCli, NegativePositionalAnglesAreAcceptedDirectlyAndAfterDoubleDash) {
  const auto a = RunSwan("wrist fk -10 110 250");
  const auto b = RunSwan("wrist fk -- -10 110 250");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(ParseOut(a)["duct_deg"], ParseOut(b)["duct_deg"]);
  const WristModel m = WristModel::Build(WristParams{});
  const FkResult fk = SolveFk(m, Vec3(DegToRad(-10), DegToRad(110), DegToRad(250)));
  EXPECT_NEAR(ParseOut(a)["duct_deg"].get<double>(), RadToDeg(fk.duct_angle), 1e-9);
}

TEST(WristCli, AScaledBackRequestIsReportedWithoutNan) {
  const auto r = RunSwan("wrist ik --delta-d 50 --delta-r 30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = ParseOut(r);
  EXPECT_EQ(j["status"], "scaled_back");
  EXPECT_LT(j["tilt_deg"].get<double>(), j["tilt_request_deg"].get<double>());
  for (const auto& t : j["theta_deg"]) EXPECT_TRUE(t.is_number());  // NaN would be printed as null
}

TEST(WristCli, JointAnglesThatCloseNoPoseExitOneWithStatus) {
  const auto r = RunSwan("wrist fk 90 90 90");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(ParseOut(r)["status"], "not_converged");
  EXPECT_NE(r.err.find("working-mode"), std::string::npos);
}

struct BadCase {
  const char* args;
  const char* must_mention;
};

TEST(WristCli, BadArgumentsExitTwoWithAMessageNamingTheFlag) {
  for (const BadCase& c : {BadCase{"wrist ik --delta-d abc --delta-r 5", "--delta-d: 'abc'"},
                           BadCase{"wrist ik --delta-d nan --delta-r 5", "--delta-d: 'nan'"},
                           BadCase{"wrist ik --delta-d 10 --delta-r inf", "--delta-r: 'inf'"},
                           BadCase{"wrist ik --delta-d 95 --delta-r 0", "[-90, 90] deg"},
                           BadCase{"wrist ik --delta-d 10 --delta-r 5 --roll 500", "--roll"},
                           BadCase{"wrist ik --delta-d 10 --delta-r 5 --tilt-max 45", "--tilt-max = 45"},
                           BadCase{"wrist ik --delta-d 10 --delta-r 5 --alpha2 30", "--alpha2 = 30"},
                           BadCase{"wrist ik --delta-d 10 --delta-r 5 --branch 0", "--branch"},
                           BadCase{"wrist fk 1 2 x", "theta: 'x'"}, BadCase{"wrist fk 1 2 1e9", "theta: '1e9'"},
                           BadCase{"wrist map --steps 1", "--steps"}, BadCase{"wrist map --alpha1 0", "--alpha1"}}) {
    const auto r = RunSwan(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;  // one line
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  // Missing or extra positional arguments are CLI11 parse errors, also exit 2.
  EXPECT_EQ(RunSwan("wrist fk 1 2").exit_code, 2);
  EXPECT_EQ(RunSwan("wrist ik --delta-r 5").exit_code, 2);
}

TEST(WristCli, NumericFlagsAreTypedWithTheirRangeInTheHelp) {
  const auto r = RunSwan("wrist ik --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--delta-d FLOAT:in [-90, 90] deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--branch INT:{-1,1}"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("TEXT"), std::string::npos) << r.out;  // no number is read as text
}

TEST(WristCli, AClampedRequestSaysSoInItsStatus) {
  const auto r = RunSwan("wrist ik --delta-d=40 --delta-r=10 --apply-limit");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = ParseOut(r);
  EXPECT_EQ(j["limit"], "clamped");
  EXPECT_EQ(j["status"], "clamped");
  const auto inside = ParseOut(RunSwan("wrist ik --delta-d=10 --delta-r=5 --apply-limit"));
  EXPECT_EQ(inside["status"], "ok");
}

TEST(WristCli, MapWritesTheConditioningGridAsCsv) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("swan_wrist_map_" + std::to_string(::getpid()) + ".csv");
  const auto r = RunSwan("wrist map --steps 6 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = testing::ReadFile(out);
  fs::remove(out);
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "tilt_deg,azimuth_deg,duct_deg,serial,parallel,inv_cond,status");
  int rows = 0;
  double min_inv = 1e9, max_tilt = 0;
  const WristModel m = WristModel::Build(WristParams{});
  while (std::getline(is, line)) {
    ++rows;
    double e, a, s, z1, z2, ic;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &e, &a, &s, &z1, &z2, &ic), 6) << line;
    min_inv = std::min(min_inv, ic);
    max_tilt = std::max(max_tilt, e);
    if (rows % 37 == 0) {  // spot-check rows against the library
      const Mat3 R = TiltTorsion(DegToRad(a), DegToRad(e), DegToRad(s));
      EXPECT_NEAR(ic, CalcSingularity(m, SolveIk(m, R).theta, R).inv_cond, 1e-8);
    }
  }
  EXPECT_EQ(rows, 6 * 6 * 6);
  EXPECT_NEAR(max_tilt, 35.0, 1e-9);
  EXPECT_GT(min_inv, 0.47);  // math.md §3.6: min 1/κ = 0.478 over ε ≤ 35°
  EXPECT_LT(min_inv, 0.55);
  EXPECT_NE(r.err.find("min inv_cond"), std::string::npos);
  // Without --out the CSV goes to stdout.
  const auto s = RunSwan("wrist map --steps 2");
  ASSERT_EQ(s.exit_code, 0);
  EXPECT_EQ(std::count(s.out.begin(), s.out.end(), '\n'), 1 + 8);
}

}  // namespace
}  // namespace swan

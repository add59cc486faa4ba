// Strict YAML loading through the parameter-visitor protocol (src/io/yaml_load_internal.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "io/yaml_load_internal.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/wrist/wrist.hpp"
#include "unit/io/test_params.hpp"

namespace swan::io_test {
namespace {

using io_internal::ApplyOverrides;
using io_internal::LoadYamlFile;
using io_internal::LoadYamlInto;
using io_internal::LoadYamlText;

struct Failure {
  std::string file;
  std::vector<Violation> violations;
  std::string what;
};

/// Loads and expects a ConfigError; returns what it carried.
Failure FailureOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)LoadYamlText<TestParams>(text, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return {e.file(), e.violations(), e.what()};
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return {};
}

/// Expects exactly one violation and returns it.
Violation OnlyViolation(const std::string& text, const std::vector<std::string>& overrides = {}) {
  Failure f = FailureOf(text, overrides);
  EXPECT_EQ(f.violations.size(), 1u) << f.what;
  return f.violations.empty() ? Violation{} : f.violations.front();
}

/// The fields of a violation a test names; the others are not checked.
struct Expected {
  std::optional<std::string> key{}, value{}, allowed{};
  std::optional<int> line{}, column{};
};

/// Expects exactly one violation for `text`, with the fields `want` names.
void ExpectOnlyViolation(const std::string& text, const Expected& want) {
  const Violation v = OnlyViolation(text);
  if (want.key) {
    EXPECT_EQ(v.key, *want.key) << text;
  }
  if (want.value) {
    EXPECT_EQ(v.value, *want.value) << text;
  }
  if (want.allowed) {
    EXPECT_EQ(v.allowed, *want.allowed) << text;
  }
  if (want.line) {
    EXPECT_EQ(v.line, *want.line) << text;
  }
  if (want.column) {
    EXPECT_EQ(v.column, *want.column) << text;
  }
}

// ---- values that load ------------------------------------------------------------------------

TEST(YamlLoad, MissingKeysKeepTheStructDefaults) {
  const TestParams p = LoadYamlText<TestParams>("dt: 0.02\n", "test.yaml", {});
  const TestParams d{};
  EXPECT_EQ(p.dt, 0.02);
  EXPECT_EQ(p.vehicle.mass, d.vehicle.mass);
  EXPECT_EQ(p.tilt_max, d.tilt_max);
  EXPECT_EQ(p.waypoints, d.waypoints);
  EXPECT_EQ(p.name, d.name);
}

TEST(YamlLoad, EveryFieldKindIsReadWithAnglesConvertedToRadians) {
  const std::string text =
      "name: 'run one'\n"
      "dt: 1\n"  // closed upper bound is allowed
      "seed: +12\n"
      "verbose: true\n"
      "tilt_max_deg: 30\n"
      "heading_deg: -180\n"
      "shape: box\n"
      "waypoints:\n"
      "  - [1, 2, 3]\n"
      "  - [-4.5, 5e2, 6]\n"
      "gains: []\n"
      "vehicle:\n"
      "  mass: 12.5\n"
      "  cg: [0.1, -0.2, 1]\n"
      "motor: {poles: 8, enabled: false}\n"
      "deep:\n"
      "  inner:\n"
      "    x: -1e300\n";
  const TestParams p = LoadYamlText<TestParams>(text, "test.yaml", {});
  EXPECT_EQ(p.name, "run one");
  EXPECT_EQ(p.dt, 1.0);
  EXPECT_EQ(p.seed, 12);
  EXPECT_TRUE(p.verbose);
  EXPECT_DOUBLE_EQ(p.tilt_max, 30.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(p.heading, -kPi);
  EXPECT_EQ(p.shape, Shape::kBox);
  ASSERT_EQ(p.waypoints.size(), 2u);
  EXPECT_EQ(p.waypoints[1], Vec3(-4.5, 500.0, 6.0));
  EXPECT_TRUE(p.gains.empty());
  EXPECT_EQ(p.vehicle.mass, 12.5);
  EXPECT_EQ(p.vehicle.cg, Vec3(0.1, -0.2, 1.0));
  EXPECT_EQ(p.motor.poles, 8);
  EXPECT_FALSE(p.motor.enabled);
  EXPECT_EQ(p.deep.inner.x, -1e300);
}

TEST(YamlLoad, RealWristParamsLoadThroughTheSameVisitor) {
  const WristParams w = LoadYamlText<WristParams>("alpha1_deg: 40\nlimit: box\nbranch: -1\n", "w.yaml", {});
  EXPECT_DOUBLE_EQ(w.alpha1, 40.0 * kPi / 180.0);
  EXPECT_EQ(w.limit, TiltLimitKind::kBox);
  EXPECT_EQ(w.branch, -1);
  const Violation v = [] {
    try {
      (void)LoadYamlText<WristParams>("alpha1_deg: 90\n", "w.yaml", {});
    } catch (const ConfigError& e) {
      return e.violations().at(0);
    }
    return Violation{};
  }();
  EXPECT_EQ(v.key, "alpha1_deg");
  EXPECT_EQ(v.allowed, "in (0, 90) deg");
}

TEST(YamlLoad, ReportTellsWhichKeysWereGivenAndWhere) {
  io_internal::LoadReport report;
  (void)LoadYamlText<TestParams>("dt: 0.5\nvehicle:\n  mass: 3\n  cg: [0, 0.5, 0]\n", "test.yaml", {"motor.poles=6"},
                                 &report);
  EXPECT_EQ(report.given_keys, (std::set<std::string>{"dt", "vehicle", "vehicle.mass", "vehicle.cg", "motor.poles"}));
  EXPECT_EQ(report.positions.at("dt"), std::make_pair(1, 5));
  EXPECT_EQ(report.positions.at("vehicle.mass"), std::make_pair(3, 9));
  EXPECT_EQ(report.positions.at("vehicle.cg[1]"), std::make_pair(4, 11));
  EXPECT_EQ(report.positions.count("motor.poles"), 0u);  // from --set: no line in the file
}

// ---- unknown keys ----------------------------------------------------------------------------

TEST(YamlLoad, UnknownKeyIsReportedWithAHintForAClosedName) {
  ExpectOnlyViolation(
      "vehicle:\n  mas: 3\n",
      {.key = "vehicle.mas", .value = "3", .allowed = "unknown key; did you mean 'mass'?", .line = 2, .column = 3});
}

TEST(YamlLoad, UnknownKeyWithNoCloseNameListsTheKnownOnes) {
  ExpectOnlyViolation("motor:\n  colour: red\n",
                      {.key = "motor.colour", .allowed = "unknown key; expected one of: resistance, poles, enabled"});
}

TEST(YamlLoad, TransposedLettersStillGetAHint) {
  EXPECT_EQ(OnlyViolation("vehilce: {}\n").allowed, "unknown key; did you mean 'vehicle'?");
}

TEST(YamlLoad, WhatNamesFileLineKeyValueAndAllowed) {
  const Failure f = FailureOf("dt: 0.1\nvehicle:\n  mas: 3\n");
  EXPECT_EQ(f.file, "test.yaml");
  EXPECT_EQ(f.what, "test.yaml:3:3: vehicle.mas = 3: unknown key; did you mean 'mass'?");
}

// ---- wrong types, non-finite and out-of-range values -----------------------------------------

TEST(YamlLoad, WordWhereANumberIsExpectedIsAViolation) {
  ExpectOnlyViolation("dt: fast\n",
                      {.key = "dt", .value = "fast", .allowed = "a number in (0, 1] s", .line = 1, .column = 5});
}

TEST(YamlLoad, QuotedNumberMappingAndSequenceAreNotNumbers) {
  EXPECT_EQ(OnlyViolation("dt: \"0.1\"\n").value, "\"0.1\"");
  EXPECT_EQ(OnlyViolation("dt: {a: 1}\n").value, "{...}");
  ExpectOnlyViolation("vehicle:\n  mass: [1, 2]\n", {.value = "[1, 2]", .allowed = "a number > 0 kg", .line = 2});
}

TEST(YamlLoad, NotANumberAndInfinitiesAreViolations) {
  for (const char* bad : {".nan", ".NaN", "nan", ".inf", "-.inf", "+.Inf", "inf", "1e999"}) {
    const Violation v = OnlyViolation(std::string("vehicle:\n  mass: ") + bad + "\n");
    EXPECT_EQ(v.key, "vehicle.mass") << bad;
    EXPECT_EQ(v.value, bad);
    EXPECT_EQ(v.allowed, "a finite number > 0 kg") << bad;
  }
}

TEST(YamlLoad, OpenBoundsExcludeTheirEndAndClosedBoundsIncludeIt) {
  EXPECT_EQ(OnlyViolation("dt: 0\n").allowed, "in (0, 1] s");
  EXPECT_EQ(OnlyViolation("dt: 1.0000000000000002\n").allowed, "in (0, 1] s");
  EXPECT_EQ(LoadYamlText<TestParams>("dt: 1\n", "t", {}).dt, 1.0);
  EXPECT_EQ(OnlyViolation("tilt_max_deg: 90\n").allowed, "in [0, 90) deg");
  EXPECT_EQ(LoadYamlText<TestParams>("tilt_max_deg: 0\n", "t", {}).tilt_max, 0.0);
  EXPECT_EQ(OnlyViolation("vehicle: {mass: -3}\n").allowed, "> 0 kg");
  EXPECT_EQ(OnlyViolation("vehicle: {mass: 0}\n").allowed, "> 0 kg");
  EXPECT_EQ(OnlyViolation("gains: [1, -0.5]\n").allowed, ">= 0");
  EXPECT_EQ(OnlyViolation("heading_deg: 1e300\n").allowed, "in [-180, 180] deg");
}

TEST(YamlLoad, IntegersRejectFractionsAndRespectBounds) {
  ExpectOnlyViolation("seed: 2.5\n", {.key = "seed", .allowed = "an integer in [0, 1000]"});
  EXPECT_EQ(OnlyViolation("seed: 1e3\n").allowed, "an integer in [0, 1000]");
  EXPECT_EQ(OnlyViolation("seed: 99999999999\n").allowed, "an integer in [0, 1000]");
  ExpectOnlyViolation("seed: 1001\n", {.value = "1001", .allowed = "in [0, 1000]"});
  EXPECT_EQ(OnlyViolation("motor: {poles: 1}\n").allowed, "in [2, 64]");
}

TEST(YamlLoad, BooleansAreOnlyTrueOrFalse) {
  for (const char* bad : {"yes", "no", "on", "True", "FALSE", "1", "\"true\""}) {
    const Violation v = OnlyViolation(std::string("verbose: ") + bad + "\n");
    EXPECT_EQ(v.allowed, "true or false") << bad;
  }
  EXPECT_TRUE(LoadYamlText<TestParams>("verbose: true\n", "t", {}).verbose);
}

TEST(YamlLoad, EnumOutsideItsNameTableIsAViolation) {
  ExpectOnlyViolation("shape: sphere\n", {.key = "shape", .value = "sphere", .allowed = "one of: cone, box"});
}

TEST(YamlLoad, NullValuesAreMissingValues) {
  ExpectOnlyViolation(
      "seed: 3\ndt:\nverbose: false\n",
      {.key = "dt", .value = "", .allowed = "missing value; expected a number in (0, 1] s", .line = 2, .column = 1});
  EXPECT_EQ(OnlyViolation("name: ~\n").allowed, "missing value; expected a string (\"\" for empty)");
  EXPECT_EQ(OnlyViolation("shape: null\n").allowed, "missing value; expected one of: cone, box");
  EXPECT_EQ(OnlyViolation("vehicle:\n").allowed, "a mapping");
}

TEST(YamlLoad, VectorsCheckShapeAndEachComponent) {
  ExpectOnlyViolation("vehicle:\n  cg: [1, 2]\n", {.key = "vehicle.cg", .allowed = "a sequence of 3 numbers"});
  ExpectOnlyViolation("vehicle:\n  cg: [0, 5, 0]\n",
                      {.key = "vehicle.cg[1]", .value = "5", .allowed = "in [-1, 1] m", .line = 2, .column = 11});
  ExpectOnlyViolation("waypoints:\n  - [1, 2, 3]\n  - [4, 5]\n", {.key = "waypoints[1]", .line = 3});
  EXPECT_EQ(OnlyViolation("waypoints: 3\n").allowed, "a sequence of [x, y, z] triples");
  ExpectOnlyViolation("gains: [1, x]\n", {.key = "gains[1]", .allowed = "a number >= 0"});
}

TEST(YamlLoad, GroupGivenAsScalarIsAViolation) {
  ExpectOnlyViolation("vehicle: 3\n", {.key = "vehicle", .allowed = "a mapping"});
}

TEST(YamlLoad, DuplicateKeysAreViolations) {
  ExpectOnlyViolation("dt: 0.1\nseed: 1\ndt: 0.2\n",
                      {.key = "dt", .allowed = "duplicate key (first given at line 1)", .line = 3});
}

TEST(YamlLoad, EveryViolationIsReportedAtOnceInLineOrder) {
  const std::string text =
      "dt: -1\n"     // 1 out of range
      "seed: 2.5\n"  // 2 not an integer
      "vehicle:\n"
      "  mass: .nan\n"            // 4 not finite
      "  colour: red\n"           // 5 unknown
      "shape: sphere\n"           // 6 not in table
      "motor: {enabled: yes}\n";  // 7 not a bool
  const Failure f = FailureOf(text);
  ASSERT_EQ(f.violations.size(), 6u) << f.what;
  const std::vector<int> lines{1, 2, 4, 5, 6, 7};
  const std::vector<std::string> keys{"dt", "seed", "vehicle.mass", "vehicle.colour", "shape", "motor.enabled"};
  for (std::size_t k = 0; k < lines.size(); ++k) {
    EXPECT_EQ(f.violations[k].line, lines[k]);
    EXPECT_EQ(f.violations[k].key, keys[k]);
  }
}

TEST(YamlLoad, FailedLoadLeavesTheTargetUntouched) {
  TestParams p;
  p.dt = 0.125;
  EXPECT_THROW(LoadYamlInto("dt: 0.5\nseed: -1\n", "t", {}, p), ConfigError);
  EXPECT_EQ(p.dt, 0.125);
}

// ---- broken documents ------------------------------------------------------------------------

TEST(YamlLoad, SyntaxErrorIsOneViolationAtItsLine) {
  const Violation v = OnlyViolation("dt: 0.1\nseed: 3\n  bad: 2\n");
  EXPECT_EQ(v.key, "");
  EXPECT_EQ(v.line, 3);
  EXPECT_GT(v.column, 0);
  EXPECT_EQ(v.allowed.rfind("YAML syntax error: ", 0), 0u) << v.allowed;
}

TEST(YamlLoad, EmptyFileAndCommentOnlyFileAreViolations) {
  for (const char* text : {"", "\n\n", "# only a comment\n"}) {
    EXPECT_EQ(OnlyViolation(text).allowed, "file is empty; expected a mapping") << text;
  }
}

TEST(YamlLoad, TopLevelThatIsNotAMappingIsAViolation) {
  EXPECT_EQ(OnlyViolation("- a\n- b\n").allowed, "the top level must be a mapping (key: value lines)");
  EXPECT_EQ(OnlyViolation("just words\n").allowed, "the top level must be a mapping (key: value lines)");
}

TEST(YamlLoad, SeveralDocumentsAreAViolation) {
  ExpectOnlyViolation("dt: 0.1\n---\ndt: 0.2\n", {.allowed = "only one YAML document is allowed", .line = 2});
}

TEST(YamlLoad, StrayCommaIsASyntaxErrorNotAnEndlessLoop) {
  // yaml-cpp 0.7's LoadAll never returns on this input; the loader must not use it.
  for (const char* text : {",", ",\na: 1\n", "--- ,\n"}) {
    const Violation v = OnlyViolation(text);
    EXPECT_EQ(v.allowed.rfind("YAML syntax error", 0), 0u) << text << ": " << v.allowed;
    EXPECT_EQ(v.line, 1) << text;
  }
}

TEST(YamlLoad, BinaryDataIsAViolationAtTheFirstBadByte) {
  const std::string png("dt: 0.1\n\x89PNG\r\n\x1a\n\0\0", 18);
  const Violation v = OnlyViolation(png);
  EXPECT_EQ(v.line, 2);
  EXPECT_EQ(v.column, 1);
  EXPECT_EQ(v.allowed, "not a text file: byte 8 is not UTF-8 text (binary data?)");
}

TEST(YamlLoad, RandomBytesNeverCrashAndOnlyThrowConfigError) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255), printable(32, 126), len(0, 300);
  const std::string alphabet = " \n\t:-[]{},#&*!|>'\"%@`?.0123456789abcdefxyz";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  int thrown = 0, loaded = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text(static_cast<std::size_t>(len(rng)), ' ');
    for (char& c : text) {
      const int mode = trial % 3;
      c = static_cast<char>(mode == 0 ? byte(rng) : mode == 1 ? printable(rng) : alphabet[pick(rng)]);
    }
    try {
      (void)LoadYamlText<TestParams>(text, "fuzz", {});
      ++loaded;
    } catch (const ConfigError& e) {
      EXPECT_FALSE(e.violations().empty());
      ++thrown;
    }
  }
  EXPECT_EQ(thrown + loaded, 3000);
  EXPECT_GT(thrown, 2900);
}

TEST(YamlLoad, DeeplyNestedInputIsAViolationNotAStackOverflow) {
  const std::string text = "dt: " + std::string(100000, '[') + "\n";
  EXPECT_FALSE(FailureOf(text).violations.empty());
}

// ---- limits (docs/reliability.md "Limits") ----------------------------------------------------

/// The one message of a refused text.
std::string OnlyAllowed(const std::string& text) {
  const Failure f = FailureOf(text);
  return f.violations.size() == 1 ? f.violations[0].allowed
                                  : "(" + std::to_string(f.violations.size()) + " violations)";
}

TEST(YamlLimits, NestingBeyondTheLimitSaysNestingIsTheProblem) {
  const int n = kMaxScenarioNesting;  // the top-level mapping is one level
  const std::string ok = "dt: " + std::string(static_cast<std::size_t>(n - 1), '[') + "1" +
                         std::string(static_cast<std::size_t>(n - 1), ']') + "\n";
  EXPECT_EQ(OnlyAllowed(ok).find("nesting"), std::string::npos);  // wrong type, but not too deep
  const std::string deep = "dt: " + std::string(static_cast<std::size_t>(n), '[') + "1" +
                           std::string(static_cast<std::size_t>(n), ']') + "\n";
  const Failure f = FailureOf(deep);
  ASSERT_EQ(f.violations.size(), 1u) << f.what;
  EXPECT_NE(f.violations[0].allowed.find("nesting deeper than 16 levels"), std::string::npos) << f.what;
  EXPECT_EQ(f.violations[0].line, 1);
  EXPECT_EQ(f.violations[0].column, 5 + n - 1);
  // Block style too, and far beyond what yaml-cpp's recursion would survive.
  std::string block;
  for (int i = 0; i < 40; ++i)
    block += std::string(static_cast<std::size_t>(2 * i), ' ') + "k" + std::to_string(i) + ":\n";
  EXPECT_NE(OnlyAllowed(block).find("nesting deeper than"), std::string::npos);
  EXPECT_NE(OnlyAllowed("dt: " + std::string(100000, '[') + "\n").find("nesting deeper than"), std::string::npos);
}

TEST(YamlLimits, AListLongerThanTheLimitIsRefusedAtItsFirstExtraElement) {
  auto list = [](std::size_t n) {
    std::string t = "waypoints:\n";
    for (std::size_t i = 0; i < n; ++i) t += "  - [1, 2, 3]\n";
    return t;
  };
  TestParams p;
  EXPECT_NO_THROW(p = LoadYamlText<TestParams>(list(kMaxScenarioListLength), "t.yaml", {}));
  EXPECT_EQ(p.waypoints.size(), kMaxScenarioListLength);
  const Failure f = FailureOf(list(kMaxScenarioListLength + 1));
  ASSERT_EQ(f.violations.size(), 1u) << f.what.substr(0, 500);
  EXPECT_NE(f.violations[0].allowed.find("a list longer than 10000 elements"), std::string::npos);
  EXPECT_EQ(f.violations[0].line, static_cast<int>(kMaxScenarioListLength) + 2);
}

TEST(YamlLimits, MoreValuesThanTheLimitAreRefusedBeforeAnyTreeIsBuilt) {
  // Lists of 9,000 numbers under a few keys: each list and each mapping is within its own limit,
  // only the total count stops them.
  std::string row = "[1";
  for (int i = 1; i < 9000; ++i) row += ", 1";
  row += "]";
  std::string t;
  for (std::size_t i = 0; i * 9001 <= kMaxScenarioNodes; ++i) t += "k" + std::to_string(i) + ": " + row + "\n";
  EXPECT_NE(OnlyAllowed(t).find("more than 100000 values in the file"), std::string::npos) << OnlyAllowed(t);
}

TEST(YamlLimits, TextLargerThanTheLimitIsRefusedWithItsSize) {
  std::string t = "dt: 0.5\n";
  t += "# " + std::string(kMaxScenarioBytes - t.size() - 3, 'x') + "\n";
  ASSERT_EQ(t.size(), kMaxScenarioBytes);
  EXPECT_NO_THROW((void)LoadYamlText<TestParams>(t, "t.yaml", {}));
  t += "\n";
  EXPECT_NE(OnlyAllowed(t).find("file is 4194305 bytes; a scenario file is at most 4194304 bytes"), std::string::npos);
}

TEST(YamlLimits, AnEndlessFileIsRefusedAfterReadingOneByteBeyondTheLimit) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "/dev/zero not available";
  try {
    (void)LoadYamlFile<TestParams>("/dev/zero", {});
    ADD_FAILURE() << "/dev/zero was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(std::string(e.what()).find("file is larger than 4194304 bytes"), std::string::npos) << e.what();
  }
}

TEST(YamlLimits, AMappingWithMoreKeysThanTheLimitIsRefusedAtTheFirstExtraKey) {
  // 90,000 keys in one block used to take 15 s (a linear duplicate search per key): refused now
  // in the streaming pass, at the 1001st key.
  std::string t;
  for (int i = 0; i < 90000; ++i) t += "key_" + std::to_string(i) + ": 1\n";
  const Failure f = FailureOf(t);
  ASSERT_EQ(f.violations.size(), 1u);
  EXPECT_NE(f.violations[0].allowed.find("a mapping with more than 1000 keys"), std::string::npos);
  EXPECT_EQ(f.violations[0].line, 1001);
}

TEST(YamlLimits, ThousandsOfUnknownKeysGiveAReportOfTheFirstHundred) {
  // 999 unknown keys at the top and 999 in a group: every one is looked up once (a hash index of
  // the mapping), and the report lists the first 100 in file order.
  std::string t, deep = "deep:\n";
  for (int i = 0; i < 999; ++i) {
    t += "key_" + std::to_string(i) + ": 1\n";
    deep += "  k" + std::to_string(i) + ": 1\n";
  }
  const Failure f = FailureOf(t + deep);
  ASSERT_EQ(f.violations.size(), 101u);
  EXPECT_EQ(f.violations[0].key, "key_0");
  EXPECT_EQ(f.violations[99].line, 100);
  EXPECT_EQ(f.violations[100].allowed, "and 1898 more problem(s), not listed");
  // In a big nested mapping a duplicate is still named with the line of the first one.
  std::string dup = "deep:\n  k0: 1\n  k0: 2\n";
  for (int i = 1; i < 990; ++i) dup += "  k" + std::to_string(i) + ": 1\n";
  const Failure g = FailureOf(dup);
  bool named = false;
  for (const Violation& v : g.violations) named = named || v.allowed == "duplicate key (first given at line 2)";
  EXPECT_TRUE(named) << g.what.substr(0, 300);
}

TEST(YamlLoad, UnreadableFileIsAConfigErrorNamingTheFile) {
  try {
    (void)LoadYamlFile<TestParams>("/nonexistent/dir/scenario.yaml", {});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/scenario.yaml");
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_EQ(e.violations()[0].allowed, "cannot open the file: No such file or directory");
  }
  try {
    (void)LoadYamlFile<TestParams>("/tmp", {});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.violations().at(0).allowed, "is a directory; expected a YAML file");
  }
}

TEST(YamlLoad, FileIsReadAndNamedInMessages) {
  const std::string path = ::testing::TempDir() + "swan_io_load_test.yaml";
  std::ofstream(path) << "vehicle:\n  mass: 42\n  lenght: 2\n";
  try {
    (void)LoadYamlFile<TestParams>(path, {});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(std::string(e.what()), path + ":3:3: vehicle.lenght = 2: unknown key; did you mean 'length'?");
  }
  std::ofstream(path) << "vehicle:\n  mass: 42\n";
  EXPECT_EQ(LoadYamlFile<TestParams>(path, {}).vehicle.mass, 42.0);
  std::remove(path.c_str());
}

// ---- --set overrides -------------------------------------------------------------------------

TEST(YamlOverride, OverridesWinOverTheFileAndReachAbsentGroups) {
  const TestParams p = LoadYamlText<TestParams>(
      "vehicle:\n  mass: 50\n", "test.yaml",
      {"vehicle.mass=90", "motor.poles=6", "vehicle.cg=[0.1, 0.2, 0.3]", "waypoints=[[1, 2, 3]]", "shape=box",
       "name=with spaces", "tilt_max_deg=20", "deep.inner.x=-2", "seed=5", "seed=9"});
  EXPECT_EQ(p.vehicle.mass, 90.0);
  EXPECT_EQ(p.motor.poles, 6);
  EXPECT_EQ(p.vehicle.cg, Vec3(0.1, 0.2, 0.3));
  ASSERT_EQ(p.waypoints.size(), 1u);
  EXPECT_EQ(p.waypoints[0], Vec3(1, 2, 3));
  EXPECT_EQ(p.shape, Shape::kBox);
  EXPECT_EQ(p.name, "with spaces");
  EXPECT_DOUBLE_EQ(p.tilt_max, 20.0 * kPi / 180.0);
  EXPECT_EQ(p.deep.inner.x, -2.0);
  EXPECT_EQ(p.seed, 9);  // the later --set wins
}

TEST(YamlOverride, UnknownOverrideKeyNamesTheOverride) {
  const Failure f = FailureOf("dt: 0.1\n", {"vehicle.mas=3"});
  EXPECT_EQ(f.file, "<--set>");
  ASSERT_EQ(f.violations.size(), 1u);
  EXPECT_EQ(f.violations[0].key, "vehicle.mas");
  EXPECT_EQ(f.violations[0].value, "3");
  EXPECT_EQ(f.violations[0].allowed, "unknown key; did you mean 'vehicle.mass'?");
  EXPECT_EQ(f.violations[0].line, 0);
  EXPECT_EQ(f.what, "<--set>: vehicle.mas = 3: unknown key; did you mean 'vehicle.mass'?");
}

TEST(YamlOverride, BadOverrideValuesAreCheckedLikeFileValues) {
  Failure f = FailureOf("dt: 0.1\n", {"dt=-1"});
  EXPECT_EQ(f.file, "<--set>");
  ASSERT_EQ(f.violations.size(), 1u);
  EXPECT_EQ(f.violations[0].key, "dt");
  EXPECT_EQ(f.violations[0].allowed, "in (0, 1] s");
  EXPECT_EQ(f.violations[0].line, 0);
  EXPECT_EQ(OnlyViolation("dt: 0.1\n", {"dt="}).allowed, "missing value; expected a number in (0, 1] s");
  EXPECT_EQ(OnlyViolation("dt: 0.1\n", {"vehicle.cg=[1, 2"}).allowed.rfind("a YAML scalar or flow sequence", 0), 0u);
  EXPECT_EQ(OnlyViolation("dt: 0.1\n", {"dt"}).allowed, "an override of the form key.path=value");
  EXPECT_EQ(OnlyViolation("dt: 0.1\n", {"vehicle=3"}).allowed, "a mapping");
}

TEST(YamlOverride, MixedFileAndOverrideViolationsAreTaggedAndListedTogether) {
  const Failure f = FailureOf("dt: 0\n", {"seed=-4", "nosuch=1"});
  EXPECT_EQ(f.file, "test.yaml");
  ASSERT_EQ(f.violations.size(), 3u) << f.what;
  EXPECT_EQ(f.violations[0].key, "dt");
  EXPECT_EQ(f.violations[0].line, 1);
  EXPECT_EQ(f.violations[1].key, "nosuch");
  EXPECT_EQ(f.violations[1].allowed, "unknown key (from --set)");
  EXPECT_EQ(f.violations[2].key, "seed");
  EXPECT_EQ(f.violations[2].allowed, "in [0, 1000] (from --set)");
}

TEST(YamlOverride, ApplyOverridesWorksOnAPresetWithoutAFile) {
  TestParams preset;
  preset.dt = 0.25;
  ApplyOverrides({"vehicle.length=3"}, preset);
  EXPECT_EQ(preset.dt, 0.25);
  EXPECT_EQ(preset.vehicle.length, 3.0);
  EXPECT_THROW(ApplyOverrides({"vehicle.length=30"}, preset), ConfigError);
  EXPECT_EQ(preset.vehicle.length, 3.0);
}

}  // namespace
}  // namespace swan::io_test

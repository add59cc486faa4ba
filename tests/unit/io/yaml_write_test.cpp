// Resolved-YAML writer and key reference (src/io/yaml_write_internal.hpp).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "io/yaml_load_internal.hpp"
#include "io/yaml_write_internal.hpp"
#include "swan/wrist/wrist.hpp"
#include "unit/io/test_params.hpp"

namespace swan::io_test {
namespace {

using io_internal::LoadYamlText;
using io_internal::WriteYaml;

TestParams Reload(const TestParams& p) { return LoadYamlText<TestParams>(WriteYaml(p), "resolved.yaml", {}); }

TEST(YamlWrite, DefaultsRoundTripBitForBit) {
  const TestParams d{};
  EXPECT_EQ(Bits(Reload(d)), Bits(d));
}

TEST(YamlWrite, AwkwardValuesRoundTripBitForBit) {
  const std::string text =
      "name: \"tab\\there \\\"quoted\\\" back\\\\slash: colon # hash\"\n"
      "dt: 0.1\n"
      "tilt_max_deg: 33.333333333333336\n"
      "heading_deg: -0.1\n"
      "quarter_deg: 1e-10\n"
      "waypoints: [[-0.0, 5e-324, 999.9999999999999], [0.30000000000000004, -1e-300, 123.456789123]]\n"
      "gains: [0, 2.2250738585072014e-308, 0.3333333333333333]\n"
      "vehicle: {mass: 1e-300, cg: [1, -1, 0.1]}\n"
      "deep: {inner: {x: -1.7976931348623157e308}}\n";
  const TestParams once = LoadYamlText<TestParams>(text, "in.yaml", {});
  const TestParams twice = Reload(once);
  EXPECT_EQ(Bits(twice), Bits(once));
  EXPECT_TRUE(std::signbit(twice.waypoints[0].x()));
  EXPECT_EQ(twice.name, "tab\there \"quoted\" back\\slash: colon # hash");
}

TEST(YamlWrite, SeededRandomScenariosRoundTripBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  auto any_double = [&] {  // spread over many magnitudes, both signs
    const double m = unit(rng) * std::pow(10.0, exponent(rng));
    return unit(rng) < 0.5 ? -m : m;
  };
  for (int trial = 0; trial < 300; ++trial) {
    // Load from text (the round-trip promise is load(write(load(x))) == load(x)).
    std::string text;
    text += "dt: " + FormatShortest(std::nextafter(unit(rng), 2.0)) + "\n";
    text += "tilt_max_deg: " + FormatShortest(unit(rng) * 89.999) + "\n";
    text += "heading_deg: " + FormatShortest((unit(rng) - 0.5) * 360.0) + "\n";
    text += "quarter_deg: " + FormatShortest(any_double()) + "\n";
    text += "seed: " + std::to_string(trial) + "\n";
    text += "deep: {inner: {x: " + FormatShortest(any_double()) + "}}\n";
    text += "vehicle: {mass: " + FormatShortest(std::abs(any_double()) + 1e-300) + "}\n";
    text += "gains: [" + FormatShortest(unit(rng)) + ", " + FormatShortest(unit(rng) * 1e-5) + "]\n";
    const TestParams once = LoadYamlText<TestParams>(text, "in.yaml", {});
    ASSERT_EQ(Bits(Reload(once)), Bits(once)) << text;
  }
}

TEST(YamlWrite, RadiansThatCameFromDegreesAreWrittenBackAsTheShortDegrees) {
  // Independent parse of the written text with yaml-cpp: the numbers a user sees.
  TestParams p;
  p.tilt_max = DegToRad(12.5);
  p.shape = Shape::kBox;
  const YAML::Node doc = YAML::Load(WriteYaml(p));
  EXPECT_EQ(doc["tilt_max_deg"].Scalar(), "12.5");
  EXPECT_EQ(doc["quarter_deg"].Scalar(), "45");  // default kPi / 4 == DegToRad(45) exactly
  EXPECT_EQ(doc["shape"].Scalar(), "box");
  EXPECT_EQ(doc["vehicle"]["mass"].as<double>(), 80.0);
  EXPECT_EQ(doc["waypoints"][1][2].as<double>(), 5.0);
  EXPECT_TRUE(doc["nothing"].IsMap());
  EXPECT_EQ(doc["nothing"].size(), 0u);
}

TEST(YamlWrite, ArbitraryRadiansMostlyHaveAnExactDegreeText) {
  // Not every double is DegToRad of some double (the map skips values); count how often the
  // writer still finds an exact text for radians that never came from degrees.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int exact = 0;
  constexpr int kTrials = 2000;
  for (int k = 0; k < kTrials; ++k) {
    const double rad = angle(rng);
    const double back = DegToRad(std::stod(io_internal::FormatAngleDegrees(rad)));
    if (std::bit_cast<std::uint64_t>(back) == std::bit_cast<std::uint64_t>(rad)) ++exact;
  }
  std::printf("[ info ] exact degree text for %d of %d random radian values\n", exact, kTrials);
  EXPECT_GT(exact, kTrials / 2);
}

TEST(YamlWrite, WristDefaultsRoundTripBitForBit) {
  const WristParams w{};
  const WristParams back = LoadYamlText<WristParams>(WriteYaml(w), "w.yaml", {});
  EXPECT_EQ(Bits(back), Bits(w));
}

TEST(KeyReference, HasOneRowPerLeafKeyWithItsMetadata) {
  const std::string md = io_internal::MakeKeyReference(TestParams{});
  std::size_t leaves = 0;
  for (const auto& k : io_internal::CollectKeys(TestParams{})) leaves += k.group ? 0 : 1;
  std::size_t lines = 0;
  for (char c : md) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, leaves + 2);  // header + separator
  EXPECT_NE(md.find("| `vehicle.mass` | kg | `80` | > 0 kg |  | paper | dry mass |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `tilt_max_deg` | deg | `35` | in [0, 90) deg |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `shape` |  | `cone` | one of: cone, box |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `deep.inner.x` |  | `1` | finite number |"), std::string::npos) << md;
  EXPECT_NE(md.find("centre of gravity \\| body axes"), std::string::npos) << md;  // pipe escaped
}

}  // namespace
}  // namespace swan::io_test

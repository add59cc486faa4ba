// The number formatter and the portable random numbers of the common layer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "swan/common/format.hpp"
#include "swan/common/random.hpp"

namespace swan {
namespace {

TEST(Format, PrintfMatchesTheCLibraryAndGrowsAsNeeded) {
  EXPECT_EQ(Printf("%s = %.3f m", "depth", 1.23456), "depth = 1.235 m");
  const std::string long_text(300, 'x');
  EXPECT_EQ(Printf("%s|%d", long_text.c_str(), 7), long_text + "|7");
  std::string out = "previous text that is longer";
  PrintfInto(out, "%g", 0.5);
  EXPECT_EQ(out, "0.5");
}

TEST(Format, FormatNumberKeepsTheRequestedSignificantDigits) {
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.3");
  EXPECT_EQ(FormatNumber(123456789.0), "1.23457e+08");
  EXPECT_EQ(FormatNumber(2.0 / 3.0, 10), "0.6666666667");
  EXPECT_EQ(FormatNumber(-0.25), "-0.25");
}

TEST(Format, FormatShortestReadsBackExactly) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::max()}) {
    const std::string text = FormatShortest(x);
    EXPECT_EQ(std::stod(text), x) << text;
    EXPECT_LE(text.size(), static_cast<std::size_t>(kMaxShortestChars));
  }
  EXPECT_EQ(FormatShortest(0.1), "0.1");  // shortest, not 0.10000000000000001
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::infinity()), "inf");
}

TEST(Random, SplitMix64MatchesThePublishedGenerator) {
  // First output of the reference SplitMix64 (Vigna's splitmix64.c) from state 0.
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64Next(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(state, 0x9E3779B97F4A7C15ULL);
}

TEST(Random, PolarNormalHasStandardMomentsAndUsesTheSpare) {
  std::uint64_t state = 12345;
  int draws = 0;
  auto uniform = [&] {
    ++draws;
    return static_cast<double>(SplitMix64Next(state) >> 11) * 0x1.0p-52 - 1.0;
  };
  PolarNormal normal;
  constexpr int kN = 200000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int beyond_2sigma = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = normal.Next(uniform);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond_2sigma += std::abs(x) > 2.0;
  }
  const double mean = sum / kN, var = sum2 / kN - mean * mean;
  // Sampling errors: mean 1/sqrt(N) = 0.0022, variance sqrt(2/N) = 0.0032; bounds at 5 of them.
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(var, 1.0, 0.016);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.1);                                      // kurtosis of a normal: 3 (s.e. 0.017)
  EXPECT_NEAR(static_cast<double>(beyond_2sigma) / kN, 0.0455, 0.0025);  // P(|x| > 2) = 4.55 %
  // One pair of uniforms per accepted point, two normals per point: draws/N -> (4/π)·2/2 = 1.273.
  EXPECT_NEAR(static_cast<double>(draws) / kN, 4.0 / M_PI, 0.01);
}

}  // namespace
}  // namespace swan

// The Gauss–Markov current variation: its innovations are white standard normals, and the process
// has the stationary variance and correlation of the continuous first-order model.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "unit/plant/plant_test_util.hpp"

namespace swan {
namespace {

using test::PlantConfig;

struct Series {
  std::vector<double> x[3];  // δ per world axis, every step
  double a{0.0}, g{0.0};     // δ⁺ = a δ + g σ N(0,1)
  Vec3 sigma{Vec3::Zero()};
};

Series Simulate(long steps, std::int64_t seed) {
  PlantConfig c;
  c.environment.current_sigma = Vec3(0.1, 0.05, 0.2);
  c.environment.current_time_constant = 0.5;
  c.environment.seed = static_cast<int>(seed);
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  Series out;
  out.a = m.current_decay();
  out.g = m.current_gain();
  out.sigma = c.environment.current_sigma;
  for (auto& v : out.x) v.reserve(static_cast<std::size_t>(steps) + 1);
  for (int i = 0; i < 3; ++i) out.x[i].push_back(s.current_variation[i]);
  for (long k = 0; k < steps; ++k) {
    EXPECT_EQ(StepPlant(m, {}, s, w, nullptr), StepStatus::kOk);
    for (int i = 0; i < 3; ++i) out.x[i].push_back(s.current_variation[i]);
  }
  return out;
}

TEST(CurrentVariation, InnovationsAreWhiteStandardNormals) {
  const Series sr = Simulate(200000, 7);
  std::vector<double> e;
  for (int i = 0; i < 3; ++i) {
    const auto& x = sr.x[i];
    for (std::size_t k = 0; k + 1 < x.size(); ++k) e.push_back((x[k + 1] - sr.a * x[k]) / (sr.g * sr.sigma[i]));
  }
  const double n = static_cast<double>(e.size());
  double m1 = 0.0, m2 = 0.0, m4 = 0.0, lag = 0.0, inside = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    m1 += e[k];
    m2 += e[k] * e[k];
    m4 += e[k] * e[k] * e[k] * e[k];
    if (k + 1 < e.size()) lag += e[k] * e[k + 1];
    if (std::abs(e[k]) < 1.0) inside += 1.0;
  }
  m1 /= n, m2 /= n, m4 /= n, lag /= n, inside /= n;
  // Four standard errors of each estimate for N(0,1) draws.
  EXPECT_LT(std::abs(m1), 4.0 / std::sqrt(n));
  EXPECT_LT(std::abs(m2 - 1.0), 4.0 * std::sqrt(2.0 / n));
  EXPECT_LT(std::abs(m4 / (m2 * m2) - 3.0), 4.0 * std::sqrt(24.0 / n));  // a uniform would give 1.8
  EXPECT_LT(std::abs(lag), 4.0 / std::sqrt(n));
  const double p = std::erf(1.0 / std::sqrt(2.0));  // P(|N| < 1) = 0.6827
  EXPECT_LT(std::abs(inside - p), 4.0 * std::sqrt(p * (1.0 - p) / n));
}

TEST(CurrentVariation, HasTheStationaryVarianceAndCorrelationOfTheFirstOrderProcess) {
  // τ = 0.5 s, 300 s: about 300 independent variance samples per axis after the 5τ start-up.
  const long steps = 300000, skip = 2500, lag = 500;  // lag = τ/dt: correlation e⁻¹
  const Series sr = Simulate(steps, 11);
  for (int i = 0; i < 3; ++i) {
    const auto& x = sr.x[i];
    double var = 0.0, cov = 0.0;
    long n = 0;
    for (long k = skip; k + lag < static_cast<long>(x.size()); ++k, ++n) {
      var += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k)];
      cov += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k + lag)];
    }
    var /= static_cast<double>(n);
    cov /= static_cast<double>(n);
    const double s2 = sr.sigma[i] * sr.sigma[i];
    // Standard error of the variance with T/(2τ) ≈ 300 effective samples: σ² sqrt(2/300) ≈ 0.08 σ².
    EXPECT_NEAR(var / s2, 1.0, 0.33) << "axis " << i;
    EXPECT_NEAR(cov / var, std::exp(-1.0), 0.2) << "axis " << i;
  }
}

}  // namespace
}  // namespace swan

// DecayFactor: the cached exp(−dt/τ) of the fixed-rate loops against std::exp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "swan/common/decay.hpp"

namespace swan {
namespace {

TEST(DecayFactor, TimeStampJitterIsAnsweredToTheRoundingOfStdExp) {
  // dt = t_k − t_{k−1} with t_k = k·h: the differences wander by a few ulps of t.
  DecayFactor decay;
  const double h = 1e-3, tau = 0.03;
  double worst = 0.0;
  double t_prev = 0.0;
  for (long k = 1; k <= 200000; ++k) {
    const double t = static_cast<double>(k) * h;
    const double dt = t - t_prev;
    t_prev = t;
    const double exact = std::exp(-dt / tau);
    worst = std::max(worst, std::abs(decay(dt, tau) - exact) / exact);
  }
  EXPECT_LT(worst, 4.0 * std::numeric_limits<double>::epsilon());
}

TEST(DecayFactor, ANewStepOrTimeConstantIsRecomputed) {
  DecayFactor decay;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> step(1e-4, 0.1), time_constant(1e-3, 2.0);
  for (int k = 0; k < 1000; ++k) {
    const double dt = step(rng), tau = time_constant(rng);
    // Exactly std::exp's bits when dt or τ changed by more than the cache tolerance.
    EXPECT_EQ(decay(dt, tau), std::exp(-dt / tau));
    EXPECT_EQ(decay(dt * (1.0 + 1e-6), tau), std::exp(-dt * (1.0 + 1e-6) / tau));
    EXPECT_EQ(decay(dt, 2.0 * tau), std::exp(-dt / (2.0 * tau)));
  }
}

}  // namespace
}  // namespace swan

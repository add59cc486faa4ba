// The water the hull moves in: mean current, depth profile and the Gauss–Markov variation with
// its portable random numbers (docs/plant.md "Current").
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "plant_internal.hpp"
#include "swan/common/random.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

// Standard normal numbers of the current variation: Marsaglia's polar method on SplitMix64
// uniforms in [−1, 1) (swan/common/random.hpp).
double Gaussian(GaussianStream& g) {
  return g.normal.Next([&g] { return static_cast<double>(SplitMix64Next(g.state) >> 11) * 0x1.0p-52 - 1.0; });
}

}  // namespace

Vec3 CalcCurrentProfile(std::span<const Vec4> rows, double y) {
  if (rows.empty()) return Vec3::Zero();
  if (!(y > rows.front()[0])) return rows.front().tail<3>();
  if (!(y < rows.back()[0])) return rows.back().tail<3>();
  // First row above y (exists and is not the first, by the two tests above).
  const auto hi =
      std::upper_bound(rows.begin(), rows.end(), y, [](double value, const Vec4& row) { return value < row[0]; });
  const Vec4& b = *hi;
  const Vec4& a = *(hi - 1);
  const double f = (y - a[0]) / (b[0] - a[0]);
  return a.tail<3>() + f * (b.tail<3>() - a.tail<3>());
}

namespace plant_internal {

GaussianStream SeedGaussianStream(int seed) {
  GaussianStream g;
  g.state = static_cast<std::uint64_t>(seed) * 0x2545F4914F6CDD1DULL + 0x1234567ULL;
  return g;
}

Vec3 WaterCurrent(const PlantModel& m, const PlantState& s) {
  Vec3 current_0 = m.environment().current + s.current_variation;
  if (!m.environment().current_profile.empty()) {
    current_0 += CalcCurrentProfile(m.environment().current_profile, s.p_0G.y());
  }
  return current_0;
}

void StepCurrentVariation(const PlantModel& m, Vec3& variation, GaussianStream& g) {
  if (!m.current_varies()) return;
  // Exact discretisation of a first-order Gauss–Markov process per world axis.
  const Vec3& sig = m.environment().current_sigma;
  for (int k = 0; k < 3; ++k) {
    const double n = Gaussian(g);
    variation[k] = m.current_decay() * variation[k] + m.current_gain() * sig[k] * n;
  }
}

}  // namespace plant_internal
}  // namespace swan

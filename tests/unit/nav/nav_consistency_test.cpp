// Monte Carlo consistency of the navigation filter: 50 seeded runs of the truth of nav_truth.hpp,
// each started with an initial error drawn from the initial covariance. At each whole second the
// ensemble-averaged NEES (position, water velocity, current, attitude) and NIS (AHRS, DVL, depth,
// fix) must lie within the two-sided 95 % chi-square bounds chi2_{0.025,0.975}(N dof) / N; the
// bounds come from ChiSquareQuantile (bisection on the regularised incomplete gamma). With
// correlated checkpoints the fraction inside is itself noisy: at least 85 % must be (95 % ideal),
// and the time average of the ensemble average must lie within 15 % of the dof. NEES is checked
// after a 40 s warm-up, NIS from the start.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "swan/nav/navigation_filter.hpp"
#include "unit/nav/nav_truth.hpp"

namespace swan {
namespace {

using navtest::MakeTruth;
using navtest::TruthRun;

constexpr int kRuns = 50;
constexpr int kSeconds = 150;
constexpr int kWarmup = 40;  // [s] NEES is checked from here on
enum Channel { kPos, kVel, kCur, kAtt, kNisAhrs, kNisDvl, kNisDepth, kNisFix, kChannels };
constexpr std::array<const char*, kChannels> kName{
    "NEES position", "NEES water velocity", "NEES current", "NEES attitude", "NIS AHRS",
    "NIS DVL",       "NIS depth",           "NIS fix"};
constexpr std::array<int, kChannels> kDof{3, 3, 3, 3, 3, 3, 1, 3};

double Nees(const Vec3& e, const Mat3& P) { return e.dot(P.ldlt().solve(e)); }

TEST(NavConsistency, NeesAndNisLieWithinTheirChiSquareBounds) {
  // sum[c][s], count[c][s]: per channel and per second.
  std::vector<std::array<double, kChannels>> sum(kSeconds + 1), cnt(kSeconds + 1);
  for (auto& a : sum) a.fill(0.0);
  for (auto& a : cnt) a.fill(0.0);
  NavParams par;
  for (int r = 0; r < kRuns; ++r) {
    const TruthRun run = MakeTruth({.seed = 1000u + static_cast<std::uint64_t>(r), .duration = kSeconds + 0.5});
    std::mt19937_64 rng(77u + static_cast<std::uint64_t>(r));
    std::normal_distribution<double> n01(0.0, 1.0);
    NavigationState g = navtest::GuessFromTruth(run.x0);
    g.sigma_p = Vec3::Constant(1.0);
    g.sigma_v = Vec3::Constant(0.1);
    g.sigma_current = Vec3::Constant(0.2);
    g.sigma_attitude = Vec3(DegToRad(2.0), DegToRad(0.5), DegToRad(0.5));
    for (int i = 0; i < 3; ++i) {
      g.p_0G[i] += g.sigma_p[i] * n01(rng);
      g.v_water_b[i] += g.sigma_v[i] * n01(rng);
      g.current_0[i] += g.sigma_current[i] * n01(rng);
    }
    g.heading += g.sigma_attitude[0] * n01(rng);
    g.pitch += g.sigma_attitude[1] * n01(rng);
    g.roll += g.sigma_attitude[2] * n01(rng);
    NavigationFilter nav(par);
    nav.Reset(g, 0.0);  // bias guess 0: the truth bias is drawn with the params' initial sigma
    std::array<long, 4> seen{0, 0, 0, 0};
    std::array<int, 4> last_sec{-1, -1, -1, -1};
    for (const auto& st : run.steps) {
      nav.Update(st.s, st.u);
      const int sec = static_cast<int>(std::floor(st.s.t + 1e-9));
      if (sec > kSeconds) break;
      const NavNis& nis = nav.last_nis();
      const std::array<long, 4> now{nis.ahrs_count, nis.dvl_count, nis.depth_count, nis.fix_count};
      const std::array<double, 4> val{nis.ahrs, nis.dvl, nis.depth, nis.fix};
      for (int c = 0; c < 4; ++c) {  // first NIS of each sensor in each second
        if (now[c] != seen[c] && last_sec[c] != sec) {
          sum[sec][kNisAhrs + c] += val[c];
          cnt[sec][kNisAhrs + c] += 1.0;
          last_sec[c] = sec;
        }
        seen[c] = now[c];
      }
      if (std::abs(st.s.t - sec) < 1e-9 && sec >= 1) {  // NEES at whole seconds
        const NavVec9& x = nav.translational_state();
        const NavMat9& P = nav.translational_covariance();
        sum[sec][kPos] += Nees(x.head<3>() - st.x.p, P.block<3, 3>(0, 0));
        sum[sec][kVel] += Nees(x.segment<3>(3) - st.x.v, P.block<3, 3>(3, 3));
        sum[sec][kCur] += Nees(x.segment<3>(6) - st.x.c, P.block<3, 3>(6, 6));
        sum[sec][kAtt] +=
            Nees(navtest::AttitudeError(nav.attitude_state(), st.x), nav.attitude_covariance().topLeftCorner<3, 3>());
        for (int c = kPos; c <= kAtt; ++c) cnt[sec][c] += 1.0;
      }
    }
  }
  for (int c = 0; c < kChannels; ++c) {
    int inside = 0, total = 0;
    double mean = 0.0;
    // NEES from the end of the start-up transient (the drag linearisation at 0.1 m/s velocity
    // errors makes the first ~40 s of water velocity and current optimistic, docs/navigation.md).
    for (int sec = c <= kAtt ? kWarmup : 1; sec <= kSeconds; ++sec) {
      const double n = cnt[sec][c];
      if (n < kRuns) continue;  // the fix NIS starts after the first latency
      const int dof_total = static_cast<int>(n) * kDof[c];
      const double lo = ChiSquareQuantile(0.025, dof_total) / n, hi = ChiSquareQuantile(0.975, dof_total) / n;
      const double avg = sum[sec][c] / n;
      inside += (avg >= lo && avg <= hi) ? 1 : 0;
      ++total;
      mean += avg;
      if (std::getenv("SWAN_NAV_TRACE") != nullptr && sec % 10 == 0)
        std::printf("  %s t=%d avg=%.3f [%.3f, %.3f]\n", kName[c], sec, avg, lo, hi);
    }
    mean /= total;
    const double frac = static_cast<double>(inside) / total;
    std::printf("%-20s dof %d: time-mean of the %d-run average %.3f, %.1f %% of %d seconds inside the 95 %% bounds\n",
                kName[c], kDof[c], kRuns, mean, 100.0 * frac, total);
    EXPECT_GE(frac, 0.85) << kName[c];
    EXPECT_NEAR(mean / kDof[c], 1.0, 0.15) << kName[c];
  }
}

}  // namespace
}  // namespace swan

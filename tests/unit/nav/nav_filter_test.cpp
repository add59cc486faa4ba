// The navigation filter on the seeded truth of nav_truth.hpp: start-up, convergence, outliers,
// latency replay, DVL dropout, current estimation (docs/navigation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "swan/common/rotation.hpp"
#include "swan/nav/navigation_filter.hpp"
#include "unit/nav/nav_truth.hpp"

namespace swan {
namespace {

using navtest::AttitudeError;
using navtest::GuessFromTruth;
using navtest::MakeTruth;
using navtest::TruthConfig;
using navtest::TruthRun;

NavigationFilter StartedAtTruth(const TruthRun& run, const NavParams& par = {}) {
  NavigationFilter nav(par);
  NavigationState g = GuessFromTruth(run.x0);
  g.sigma_p = Vec3::Constant(0.1);
  g.sigma_v = Vec3::Constant(0.02);
  g.sigma_current = Vec3::Constant(0.3);
  g.sigma_attitude = Vec3(DegToRad(0.5), DegToRad(0.1), DegToRad(0.1));
  nav.Reset(g, 0.0, run.x0.b);
  return nav;
}

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.841459, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 3), 16.26624, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 100), 129.5612, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 100), 74.22193, 1e-3);
  EXPECT_THROW(ChiSquareQuantile(1.0, 3), std::invalid_argument);
}

TEST(NavigationFilter, StartsFromFirstAhrsSampleAndFirstFix) {
  NavigationFilter nav(NavParams{});
  NavSamples s;
  s.t = 0.01;
  EXPECT_TRUE(nav.Update(s, {}).health & kNavNotInitialised);
  s.t = 0.02;
  s.ahrs = {true, 0.02, 0.3, 0.05, -0.02, Vec3::Zero()};
  s.depth = {true, 0.02, 12.0};
  s.dvl = {true, 0.02, Vec3(1.0, 0.0, 0.0)};
  EXPECT_TRUE(nav.Update(s, {}).health & kNavNotInitialised);
  EXPECT_NEAR(nav.state().heading, 0.3, 1e-12);
  s.t = 0.03;
  s.fix = {true, 0.03, Vec3(4.0, -11.0, 2.0)};
  const NavigationState& o = nav.Update(s, {});
  EXPECT_FALSE(o.health & kNavNotInitialised);
  EXPECT_TRUE(nav.initialised());
  EXPECT_NEAR(o.p_0G.x(), 4.0, 1e-9);
  EXPECT_NEAR(o.p_0G.y(), -12.0, 1e-9);  // depth wins for the vertical
  EXPECT_NEAR(o.v_b.x(), 1.0, 1e-9);
}

TEST(NavigationFilter, OutputsFollowTheAttitudeConvention) {
  const TruthRun run = MakeTruth({.seed = 3, .duration = 5.0});
  NavigationFilter nav = StartedAtTruth(run);
  for (const auto& st : run.steps) nav.Update(st.s, st.u);
  const NavigationState& o = nav.state();
  const Mat3 R = RotationFromEuler({o.heading, o.pitch, o.roll});
  EXPECT_LT((o.v_b - (o.v_water_b + R.transpose() * o.current_0)).norm(), 1e-12);
  EXPECT_LT((o.w_b - (run.steps.back().s.ahrs.gyro - nav.gyro_bias())).norm(), 1e-15);
}

TEST(NavigationFilter, ConvergesFromFiveMetresAndTwentyDegreesOff) {
  double worst_p = 0.0, worst_h = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const TruthRun run = MakeTruth({.seed = seed, .duration = 60.0});
    NavigationFilter nav(NavParams{});
    NavigationState g = GuessFromTruth(run.x0);
    g.p_0G += Vec3(3.0, 0.0, 4.0);  // 5 m
    g.heading += DegToRad(20.0);
    g.sigma_p = Vec3::Constant(5.0);
    g.sigma_attitude = Vec3(DegToRad(20.0), DegToRad(1.0), DegToRad(1.0));
    nav.Reset(g, 0.0);
    for (const auto& st : run.steps) {
      nav.Update(st.s, st.u);
      if (st.s.t >= 20.0) {
        worst_p = std::max(worst_p, (nav.state().p_0G - st.x.p).norm());
        worst_h = std::max(worst_h, std::abs(AttitudeError(nav.attitude_state(), st.x)[0]));
      }
    }
  }
  std::printf("convergence: worst |p err| after 20 s = %.3f m, worst heading err = %.3f deg\n", worst_p,
              RadToDeg(worst_h));
  EXPECT_LT(worst_p, 0.3);
  EXPECT_LT(worst_h, DegToRad(0.5));
}

TEST(NavigationFilter, OutlierFixIsRejectedAndLeavesTheStateUnchanged) {
  TruthConfig cfg{.seed = 7, .duration = 60.0, .outlier_fix = 30};
  const TruthRun with = MakeTruth(cfg);
  TruthRun without = with;
  int outlier_step = -1;
  for (std::size_t k = 0; k < without.steps.size(); ++k) {
    auto& f = without.steps[k].s.fix;
    if (f.fresh && std::abs(f.t - 30.0) < 1e-9) {
      f.fresh = false;
      outlier_step = static_cast<int>(k);
    }
  }
  ASSERT_GT(outlier_step, 0);
  NavigationFilter a = StartedAtTruth(with), b = StartedAtTruth(without);
  for (std::size_t k = 0; k < with.steps.size(); ++k) {
    a.Update(with.steps[k].s, with.steps[k].u);
    b.Update(without.steps[k].s, without.steps[k].u);
    if (static_cast<int>(k) == outlier_step) {
      EXPECT_TRUE(a.state().health & kNavFixRejected);
      EXPECT_GT(a.last_nis().fix, 1000.0);
    }
    if (static_cast<int>(k) >= outlier_step && static_cast<int>(k) < outlier_step + 100) {
      ASSERT_EQ(a.translational_state(), b.translational_state()) << "step " << k;
      ASSERT_EQ(a.translational_covariance(), b.translational_covariance());
    }
    if (static_cast<int>(k) == outlier_step + 100) {
      EXPECT_FALSE(a.state().health & kNavFixRejected);
    }
  }
  EXPECT_EQ(a.counters().fix_rejected, 1);
  EXPECT_EQ(a.counters().fix_accepted, b.counters().fix_accepted);
  EXPECT_EQ(b.counters().fix_rejected, 0);
  EXPECT_EQ(a.counters().fix_accepted, 58);  // fixes of t = 1..59 s arrive by 60 s, one is the outlier
}

TEST(NavigationFilter, PersistentJumpOfTheFixesIsForcedInAfterMaxRejections) {
  TruthRun run = MakeTruth({.seed = 8, .duration = 60.0});
  const Vec3 jump(15.0, 0.0, -10.0);
  for (auto& st : run.steps) {
    if (st.s.fix.fresh && st.s.fix.t >= 20.0) st.s.fix.p_0G += jump;
  }
  NavParams par;
  NavigationFilter nav = StartedAtTruth(run, par);
  for (const auto& st : run.steps) nav.Update(st.s, st.u);
  EXPECT_EQ(nav.counters().fix_rejected, par.max_rejections);
  EXPECT_EQ(nav.counters().fix_forced, 1);
  EXPECT_LT((nav.state().p_0G - (run.steps.back().x.p + jump)).norm(), 0.3);
  EXPECT_FALSE(nav.state().health & kNavFixRejected);
}

TEST(NavigationFilter, LateFixAgreesWithTheSameFixOnTimeAfterReplay) {
  TruthConfig cfg{.seed = 11, .duration = 40.0};
  const TruthRun late = MakeTruth(cfg);
  cfg.fix_latency_steps = 0;
  const TruthRun prompt = MakeTruth(cfg);
  NavigationFilter a = StartedAtTruth(late), b = StartedAtTruth(prompt);
  int compared = 0;
  double worst_x = 0.0, worst_P = 0.0;
  for (std::size_t k = 0; k < late.steps.size(); ++k) {
    a.Update(late.steps[k].s, late.steps[k].u);
    b.Update(prompt.steps[k].s, prompt.steps[k].u);
    ASSERT_EQ(a.attitude_state(), b.attitude_state());
    if (late.steps[k].s.fix.fresh) {
      worst_x = std::max(worst_x, (a.translational_state() - b.translational_state()).cwiseAbs().maxCoeff());
      worst_P = std::max(worst_P, (a.translational_covariance() - b.translational_covariance()).cwiseAbs().maxCoeff());
      ++compared;
    }
  }
  std::printf("latency replay: %d fixes, max |dx| = %.3g, max |dP| = %.3g\n", compared, worst_x, worst_P);
  EXPECT_EQ(compared, 39);
  EXPECT_EQ(a.counters().replays, 39);
  EXPECT_LT(worst_x, 1e-12);
  EXPECT_LT(worst_P, 1e-15);
}

TEST(NavigationFilter, FixBetweenTwoStepsIsFusedAtItsTime) {
  const TruthRun run = MakeTruth({.seed = 12, .duration = 30.0});
  NavigationFilter on_grid = StartedAtTruth(run), off_grid = StartedAtTruth(run);
  for (const auto& st : run.steps) {
    on_grid.Update(st.s, st.u);
    NavSamples s = st.s;
    if (s.fix.fresh) s.fix.t += 0.004;  // 4 ms after the described step: inside the next step
    off_grid.Update(s, st.u);
  }
  EXPECT_EQ(off_grid.counters().fix_accepted, on_grid.counters().fix_accepted);
  EXPECT_EQ(off_grid.counters().fix_dropped, 0);
  EXPECT_LT((off_grid.state().p_0G - on_grid.state().p_0G).norm(), 0.02);
}

TEST(NavigationFilter, DvlDropoutGrowsTheSigmasSetsStaleAndRecovers) {
  const TruthRun run = MakeTruth({.seed = 21, .duration = 100.0, .dvl_drop_start = 60.0, .dvl_drop_end = 70.0});
  NavigationFilter nav = StartedAtTruth(run);
  double sv_before = 0, sp_before = 0, sv_end = 0, sp_drop_max = 0, err_drop_max = 0, sv_after = 0, verr_after = 0;
  bool stale_seen = false, stale_after = false;
  for (const auto& st : run.steps) {
    const NavigationState& o = nav.Update(st.s, st.u);
    const double t = st.s.t;
    const Vec3 v_err = o.v_water_b - st.x.v;
    if (std::abs(t - 59.99) < 1e-6) {
      sv_before = o.sigma_v.norm();
      sp_before = o.sigma_p.norm();
    }
    if (t >= 60.0 && t < 70.0) {
      sp_drop_max = std::max(sp_drop_max, o.sigma_p.norm());
      err_drop_max = std::max(err_drop_max, (o.p_0G - st.x.p).norm());
      if (o.health & kNavDvlStale) stale_seen = true;
      if (t < 62.0) {
        EXPECT_FALSE(o.health & kNavDvlStale) << t;
      }
    }
    if (std::abs(t - 69.99) < 1e-6) sv_end = o.sigma_v.norm();
    if (t > 75.0) {
      stale_after = stale_after || (o.health & kNavDvlStale);
      sv_after = std::max(sv_after, o.sigma_v.norm());
      verr_after = std::max(verr_after, v_err.norm());
    }
  }
  std::printf(
      "dvl dropout: sigma_v %.4f -> %.4f m/s, sigma_p %.3f -> max %.3f m, max |p err| %.3f m, after: sigma_v %.4f, |v "
      "err| %.4f\n",
      sv_before, sv_end, sp_before, sp_drop_max, err_drop_max, sv_after, verr_after);
  EXPECT_TRUE(stale_seen);
  EXPECT_FALSE(stale_after);
  EXPECT_GT(sv_end, 2.0 * sv_before);
  EXPECT_GT(sp_drop_max, 1.2 * sp_before);
  EXPECT_LT(err_drop_max, 0.5);
  EXPECT_LT(sv_after, 1.5 * sv_before);
  EXPECT_LT(verr_after, 0.05);
}

TEST(NavigationFilter, AhrsSilenceSetsTheAhrsStaleBit) {
  TruthRun run = MakeTruth({.seed = 22, .duration = 20.0});
  for (auto& st : run.steps) {
    if (st.s.t > 10.0) st.s.ahrs.fresh = false;
  }
  NavigationFilter nav = StartedAtTruth(run);
  for (const auto& st : run.steps) {
    const NavigationState& o = nav.Update(st.s, st.u);
    if (st.s.t < 12.0) {
      EXPECT_FALSE(o.health & kNavAhrsStale);
    }
  }
  EXPECT_TRUE(nav.state().health & kNavAhrsStale);
  EXPECT_FALSE(nav.state().health & kNavDvlStale);
}

TEST(NavigationFilter, EstimatesTheWaterCurrent) {
  // The current starts unknown (0 ± 0.3 m/s); the truth is 0.36 m/s and random-walks.
  double worst = 0.0, worst_in_sigma = 0.0, sum2 = 0.0, sig = 0.0;
  long n = 0;
  for (std::uint64_t seed = 31; seed <= 40; ++seed) {
    const TruthRun run = MakeTruth({.seed = seed, .duration = 120.0, .current0 = Vec3(0.3, 0.0, -0.2)});
    NavigationFilter nav(NavParams{});
    NavigationState g = GuessFromTruth(run.x0);
    g.current_0.setZero();
    nav.Reset(g, 0.0);
    for (const auto& st : run.steps) {
      const NavigationState& o = nav.Update(st.s, st.u);
      if (st.s.t >= 60.0) {
        const Vec3 e = o.current_0 - st.x.c;
        worst = std::max(worst, e.cwiseAbs().maxCoeff());
        worst_in_sigma = std::max(worst_in_sigma, e.cwiseQuotient(o.sigma_current).cwiseAbs().maxCoeff());
        sum2 += e.squaredNorm() / 3.0;
        sig += o.sigma_current.squaredNorm() / 3.0;
        ++n;
      }
    }
  }
  std::printf("current after 60 s (10 runs): rms error %.4f m/s, rms sigma %.4f m/s, worst %.4f m/s = %.2f sigma\n",
              std::sqrt(sum2 / static_cast<double>(n)), std::sqrt(sig / static_cast<double>(n)), worst, worst_in_sigma);
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(n)), 0.02);
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(worst_in_sigma, 4.5);
}

// model_accel_noise_at_rest blends the water velocity's process noise with the estimated speed
// over ground: one prediction of a filter with the blend must give the covariance of a filter
// without it whose single density is the blend's value at that speed (docs/navigation.md §8).
NavMat9 CovarianceAfterOnePrediction(const NavParams& par, const Vec3& v_water, const Vec3& current) {
  NavigationFilter nav(par);
  NavigationState g;
  g.v_water_b = v_water;
  g.current_0 = current;
  g.sigma_p = Vec3::Constant(0.1);
  g.sigma_v = Vec3::Constant(0.02);
  g.sigma_current = Vec3::Constant(0.05);
  g.sigma_attitude = Vec3::Constant(DegToRad(0.5));
  nav.Reset(g, 0.0);
  NavSamples s;
  s.t = 0.1;
  s.ahrs = {true, 0.1, 0.0, 0.0, 0.0, Vec3::Zero()};
  nav.Update(s, {});
  return nav.translational_covariance();
}

TEST(NavigationFilter, AccelNoiseAtRestBlendsWithTheSpeedOverGround) {
  NavParams blend;
  blend.model_accel_noise = 0.02;
  blend.model_accel_noise_at_rest = 0.005;
  blend.rest_speed = 0.2;
  const auto plain = [](double density) {
    NavParams p;
    p.model_accel_noise = density;
    p.model_accel_noise_at_rest = 0.0;  // one density at every speed
    return p;
  };
  struct Case {
    Vec3 v_water, current;
    double density;  // the blend's value: 0.005 + 0.015 min(1, (speed/0.2)²)
  };
  const Case cases[] = {
      {Vec3::Zero(), Vec3::Zero(), 0.005},                 // at rest
      {Vec3(0.1, 0.0, 0.0), Vec3::Zero(), 0.00875},        // half the rest speed: a quarter of the way
      {Vec3(0.3, 0.0, 0.0), Vec3::Zero(), 0.02},           // beyond the rest speed
      {Vec3(0.2, 0.0, 0.0), Vec3(-0.2, 0.0, 0.0), 0.005},  // holding against a current: at rest over ground
      {Vec3::Zero(), Vec3(0.0, 0.0, 0.3), 0.02},           // carried by a current
  };
  for (const Case& c : cases) {
    const NavMat9 got = CovarianceAfterOnePrediction(blend, c.v_water, c.current);
    const NavMat9 want = CovarianceAfterOnePrediction(plain(c.density), c.v_water, c.current);
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-15) << "density " << c.density;
  }
  // The blend is on by default (docs/navigation.md §8), and at rest it does change the covariance
  // (so the comparisons above are not between two equal filters).
  EXPECT_GT(NavParams{}.model_accel_noise_at_rest, 0.0);
  const NavMat9 rest_off = CovarianceAfterOnePrediction(plain(0.02), Vec3::Zero(), Vec3::Zero());
  const NavMat9 rest_blend = CovarianceAfterOnePrediction(blend, Vec3::Zero(), Vec3::Zero());
  EXPECT_GT(rest_off(3, 3) - rest_blend(3, 3), 0.5 * (0.02 * 0.02 - 0.005 * 0.005) * 0.1);
}

}  // namespace
}  // namespace swan

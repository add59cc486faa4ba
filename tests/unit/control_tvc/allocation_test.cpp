// Allocation (the paper's TCS): exact three-term command (math.md §3.4, D2) checked against the
// wrist's Newton FK, an independent algorithm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "swan/common/rotation.hpp"
#include "swan/control/allocation.hpp"

namespace swan {
namespace {

// Requested thrust axis in {s} of the roll-free frame (math.md §1.4).
Vec3 RequestAxisS(const Deflection& d) {
  const Vec3 t_b = ThrustAxisBody(d);
  return Vec3(t_b.y(), t_b.z(), t_b.x());
}

double AngleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// FK thrust axis of the hull's {s}, rotated back into the roll-free frame: t_L = Rz(ϑ) t_s.
Vec3 FkAxisRollFree(const WristModel& m, const Vec3& theta, double roll) {
  const FkResult fk = SolveFk(m, theta);
  EXPECT_NE(fk.status, FkStatus::kNotConverged);
  return Rz(roll) * (fk.R_sp * Vec3::UnitZ());
}

AllocationParams Unlimited() {
  AllocationParams p;
  p.joint_rate_max = 1e12;
  p.rate_filter_time = 0.0;
  return p;
}

TEST(Allocation, FkOfTheCommandedAnglesPointsAlongTheRequestForAnyDuctAngleAndRoll) {
  const WristModel m = WristModel::Build(WristParams{});
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> tilt(0.0, 0.97 * m.params().tilt_max);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> duct(-30.0, 30.0);
  std::uniform_real_distribution<double> roll(-0.6, 0.6);
  double worst = 0.0, worst_duct = 0.0;
  for (int k = 0; k < 400; ++k) {
    ThrustAllocator alloc(m, Unlimited());
    const Deflection d = ToDeflection({tilt(rng), angle(rng)});
    const double sigma = duct(rng), r = roll(rng);
    const AllocationOutput& o = alloc.Update(d, sigma, r, 1e-3);
    ASSERT_EQ(o.limit, LimitStatus::kInside);
    ASSERT_EQ(o.ik, IkStatus::kOk);
    worst = std::max(worst, AngleBetween(FkAxisRollFree(m, o.theta_ref, r), RequestAxisS(d)));
    // The FK duct phase seen from the rolled hull is σ − ϑ (mod 2π).
    const FkResult fk = SolveFk(m, o.theta_ref);
    worst_duct = std::max(worst_duct, std::abs(WrapPi(fk.duct_angle - (sigma - r))));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_duct, 1e-8);
}

TEST(Allocation, TiltBeyondTheConeIsClampedAlongItsAzimuthAndCounted) {
  const WristModel m = WristModel::Build(WristParams{});
  ThrustAllocator alloc(m, Unlimited());
  const TiltAzimuth req{DegToRad(50.0), DegToRad(30.0)};
  const AllocationOutput& o = alloc.Update(ToDeflection(req), 0.0, 0.0, 1e-3);
  EXPECT_EQ(o.limit, LimitStatus::kClamped);
  EXPECT_EQ(alloc.counters().clamped, 1);
  const Vec3 t = FkAxisRollFree(m, o.theta_ref, 0.0);
  EXPECT_NEAR(std::acos(t.z()), m.params().tilt_max, 1e-9);
  EXPECT_NEAR(std::atan2(t.y(), t.x()), req.azimuth, 1e-9);
}

// Max angle between the FK thrust axis and the request while σ spins through `turns` turns.
struct SpinResult {
  double exact_max_error{0.0};
  double naive_max_error{0.0};
  Vec3 theta_advance{Vec3::Zero()};
};

SpinResult SpinDuct(double tilt_deg, double turns) {
  const WristModel m = WristModel::Build(WristParams{});
  AllocationParams ap;  // default rate limit: the spin is slow enough never to hit it
  ap.rate_filter_time = 0.0;
  ThrustAllocator alloc(m, ap);
  const Deflection d = ToDeflection({DegToRad(tilt_deg), DegToRad(40.0)});
  const Vec3 want = RequestAxisS(d);
  const double dt = 1e-3;
  // About −6 rad/s (the torque-balance duct speed at full thrust), ending exactly at −turns.
  const int steps = static_cast<int>(std::lround(turns * kTwoPi / 6.0 / dt));
  const double rate = -turns * kTwoPi / (steps * dt);
  const IkResult naive0 = SolveThrustIk(m, d, 0.0, 0.0);
  alloc.Reset(naive0.theta);  // start on the request, as after a settled move
  alloc.Update(d, 0.0, 0.0, dt);
  const Vec3 theta0 = alloc.output().theta_ref;
  SpinResult r;
  Mat3 R_prev = SolveFk(m, theta0).R_sp;
  Mat3 R_naive = R_prev;
  for (int k = 1; k <= steps; ++k) {
    const double sigma = rate * k * dt;
    const AllocationOutput& o = alloc.Update(d, sigma, 0.0, dt);
    EXPECT_FALSE(o.rate_limited);
    const FkResult fk = SolveFk(m, o.theta_ref, &R_prev);
    R_prev = fk.R_sp;
    r.exact_max_error = std::max(r.exact_max_error, AngleBetween(fk.R_sp * Vec3::UnitZ(), want));
    // Naive paper reading: orientation term at σ = 0 plus the common-mode σ on all three motors.
    const Vec3 naive = naive0.theta + Vec3::Constant(sigma);
    const FkResult fkn = SolveFk(m, naive, &R_naive);
    R_naive = fkn.R_sp;
    r.naive_max_error = std::max(r.naive_max_error, AngleBetween(fkn.R_sp * Vec3::UnitZ(), want));
  }
  r.theta_advance = alloc.output().theta_ref - theta0;
  return r;
}

TEST(Allocation, SpinningTheDuctAtTwentyDegreesTiltKeepsTheThrustAxisWhereTheNaiveCommandSwingsIt) {
  const SpinResult r = SpinDuct(20.0, 3.0);
  std::printf("duct spin, 3 turns at 20 deg tilt: exact (D2) max axis error %.2e deg, naive common mode %.2f deg\n",
              RadToDeg(r.exact_max_error), RadToDeg(r.naive_max_error));
  EXPECT_LT(r.exact_max_error, 1e-9);
  // Common mode precesses the axis about the hull axis: up to 2ε = 40° away at half a turn.
  EXPECT_GT(r.naive_max_error, DegToRad(39.0));
  EXPECT_LT(r.naive_max_error, DegToRad(40.0) + 1e-6);
  // Continuous unwrapping: every motor advanced exactly three turns (backwards, σ̇ < 0).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.theta_advance(i), -3.0 * kTwoPi, 1e-9);
}

TEST(Allocation, JointRateLimitScalesTheWholeStepAndTheReferenceStillArrives) {
  const WristModel m = WristModel::Build(WristParams{});
  AllocationParams ap;
  ap.joint_rate_max = 2.0;
  ap.rate_filter_time = 0.0;
  ThrustAllocator alloc(m, ap);
  const double dt = 1e-3;
  const Deflection d{DegToRad(20.0), DegToRad(-15.0)};
  const IkResult target = SolveThrustIk(m, d, 0.0, 0.0);
  Vec3 prev = alloc.output().theta_ref;
  int limited = 0;
  for (int k = 0; k < 2000; ++k) {
    const AllocationOutput& o = alloc.Update(d, 0.0, 0.0, dt);
    const Vec3 step = o.theta_ref - prev;
    ASSERT_LE(step.cwiseAbs().maxCoeff(), ap.joint_rate_max * dt * (1.0 + 1e-12));
    ASSERT_NEAR((o.theta_ref_rate - step / dt).norm(), 0.0, 1e-9);
    limited += o.rate_limited ? 1 : 0;
    prev = o.theta_ref;
  }
  EXPECT_GT(limited, 10);
  EXPECT_EQ(alloc.counters().rate_limited, limited);
  EXPECT_LT((alloc.output().theta_ref - target.theta).norm(), 1e-12);
}

TEST(Allocation, ReferenceRateMatchesTheAnalyticDuctSpinRate) {
  // At ε = 0 a duct spin σ̇ moves all motors at σ̇ (math.md §3.5: θ̇ = σ̇ (1,1,1)).
  const WristModel m = WristModel::Build(WristParams{});
  AllocationParams ap;
  ap.rate_filter_time = 0.002;
  ThrustAllocator alloc(m, ap);
  const double dt = 1e-3;
  for (int k = 0; k <= 100; ++k) alloc.Update({}, 3.0 * k * dt, 0.0, dt);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(alloc.output().theta_ref_rate(i), 3.0, 1e-6);
}

}  // namespace
}  // namespace swan

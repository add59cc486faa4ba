// Hover at rest over the ground in a current against the straight-flight trim, the plant itself
// and hand balances (docs/linearization.md §8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis_test_util.hpp"
#include "swan/analysis/hover_trim.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/wrist/thrust.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {
namespace {

using test::DefaultPlant;

constexpr double kDuctRateMax = 8.0;  // controller.tvc.duct.duct_rate_max default [rad/s]

// (1) Two solvers: the current from dead ahead (and from below ahead) is the straight flight at
// U = |c| and γ = the flow's elevation, solved by FindTrim on three free variables.
TEST(HoverTrim, AHeadCurrentIsTheStraightFlightTrimAtItsSpeed) {
  const PlantModel m = DefaultPlant();
  struct Case {
    double speed, climb_deg;
  };
  for (const Case c : {Case{0.3, 0.0}, Case{1.0, 0.0}, Case{1.0, 2.0}, Case{0.5, -3.0}}) {
    const double g = DegToRad(c.climb_deg);
    const TrimResult s = FindTrim(m, {.speed = c.speed, .climb = g});
    ASSERT_TRUE(s.ok) << s.reason;
    // The vehicle moves through the water at U (cos γ, sin γ, 0): the water flows at −that.
    const HoverTrimResult h =
        FindHoverTrim(m, {.current_earth = -c.speed * Eigen::Vector3d(std::cos(g), std::sin(g), 0.0)});
    ASSERT_TRUE(h.ok) << h.reason;
    std::printf("U %.1f gamma %.0f: pitch %.6f / %.6f deg, n %.6f / %.6f, dd %.6f / %.6f deg\n", c.speed, c.climb_deg,
                RadToDeg(h.pitch), RadToDeg(s.pitch), h.prop_speed, s.prop_speed, RadToDeg(h.delta_d),
                RadToDeg(s.delta_d));
    EXPECT_NEAR(h.pitch, s.pitch, 1e-8);
    EXPECT_NEAR(h.prop_speed, s.prop_speed, 1e-8);
    EXPECT_NEAR(h.delta_d, s.delta_d, 1e-8);
    EXPECT_NEAR(h.thrust, s.thrust, 1e-7);
    EXPECT_NEAR(h.roll, 0.0, 1e-9);
    EXPECT_NEAR(h.delta_r, 0.0, 1e-9);
    EXPECT_NEAR(h.roll_torque, 0.0, 1e-9);
    // The relative velocity is the straight flight's (u, v).
    EXPECT_NEAR(h.relative_velocity.x(), s.x[kXu], 1e-9);
    EXPECT_NEAR(h.relative_velocity.y(), s.x[kXv], 1e-9);
  }
}

// (3) Closed forms: no current is the trivial hover (B = W: n = 0); a horizontal current with the
// heading into it needs T = d2x |c|² along the level hull, from the heading atan2(c_z, −c_x).
TEST(HoverTrim, IntoTheCurrentTheThrustIsTheAxialDragByHand) {
  const PlantModel m = DefaultPlant();
  const HoverTrimResult zero = FindHoverTrim(m, {});
  ASSERT_TRUE(zero.ok) << zero.reason;
  EXPECT_EQ(zero.prop_speed, 0.0);
  EXPECT_EQ(zero.thrust, 0.0);
  for (const double deg : {0.0, 45.0, 90.0, 135.0, -120.0}) {
    for (const double speed : {0.1, 0.2}) {
      const double a = DegToRad(deg);
      // The current flows towards the bearing a + 180°: it comes from the bearing a.
      const Eigen::Vector3d c = speed * Eigen::Vector3d(-std::cos(a), 0.0, std::sin(a));
      const HoverTrimResult h = FindHoverTrim(m, {.current_earth = c, .heading_mode = HoverHeading::kIntoCurrent});
      ASSERT_TRUE(h.ok) << h.reason;
      EXPECT_NEAR(WrapPi(h.heading - a), 0.0, 1e-12) << deg;
      const double drag = m.hull().d2x * speed * speed;
      EXPECT_NEAR(h.thrust, drag, 1e-9 * drag);
      EXPECT_NEAR(h.prop_speed, std::sqrt(drag / m.thrust_gain()), 1e-9);
      EXPECT_NEAR(h.pitch, 0.0, 1e-9);
      EXPECT_NEAR(h.roll, 0.0, 1e-9);
      EXPECT_NEAR(h.delta_d, 0.0, 1e-9);
      EXPECT_NEAR(h.delta_r, 0.0, 1e-9);
    }
  }
}

// Runs the plant 5 s from rest at the trim attitude with the wrist posed by IK (drives stuck, the
// duct held) and the propeller at the trim speed times `n_factor`; returns the final velocity over
// ground and displacement.
std::pair<double, double> HoldInThePlant(const HoverTrimResult& h, double n_factor) {
  EnvironmentParams env;
  env.current = h.current_earth;
  const PlantModel m = PlantModel::Build(HullParams{}, PropellerParams{}, DuctParams{}, DriveParams{}, env,
                                         PlantNumerics{}, WristModel::Build(WristParams{}));
  PlantState s = MakeInitialState(m, InitialConditions{.heading = h.heading, .pitch = h.pitch, .roll = h.roll});
  s.theta = SolveThrustIk(m.wrist(), {h.delta_d, h.delta_r}, 0.0, 0.0).theta;
  s.prop_speed = n_factor * h.prop_speed;
  PlantScratch w = MakeScratch(m, s);
  const Vec3 p0 = s.p_0G;
  ActuatorCommand cmd;
  cmd.prop_speed = s.prop_speed;
  for (int k = 0; k < 5000; ++k) EXPECT_EQ(StepPlant(m, cmd, s, w), StepStatus::kOk);
  return {s.v_b.norm(), (s.p_0G - p0).norm()};
}

// (2) The trim is an equilibrium of the plant: held 5 s it stays put; 10 % less propeller speed
// does not (the check can fail).
TEST(HoverTrim, ThePlantStaysAtRestAtTheTrim) {
  const PlantModel m = DefaultPlant();
  // 0.2 m/s from 45° off the bow at heading 0, seen by a hull weathervaned into it, and a
  // downward part that makes the flow come from below: pitch and δd are not zero.
  const Eigen::Vector3d c = CurrentAtHeading(DegToRad(45.0), 0.2, 0.0, -0.02);
  const HoverTrimResult h = FindHoverTrim(m, {.current_earth = c, .heading_mode = HoverHeading::kIntoCurrent});
  ASSERT_TRUE(h.ok) << h.reason;
  EXPECT_GT(std::abs(h.delta_d), DegToRad(0.1));
  const auto [v, drift] = HoldInThePlant(h, 1.0);
  const auto [v_off, drift_off] = HoldInThePlant(h, 0.9);
  std::printf(
      "pitch %.3f deg, dd %.3f deg, n %.4f: after 5 s |v| = %.3g m/s, drift %.3g m (n -10 %%: %.3g m/s, %.3g m)\n",
      RadToDeg(h.pitch), RadToDeg(h.delta_d), h.prop_speed, v, drift, v_off, drift_off);
  EXPECT_LT(v, 1e-3);
  EXPECT_LT(drift, 2e-3);
  EXPECT_GT(v_off, 5e-3);
}

// (3) Across the hull at a preset heading. With the roll torque at the duct's balance (τ_roll = 0)
// the roll balance gives ϑ = 0 and the yaw balance |PG| T cos δd sin δr = 0 gives δr = 0, so the
// sway balance needs no flow across the hull: nothing across is holdable. The only other trims
// (found from a start away from the symmetric one) hold the hull rolled far over with a roll
// torque beyond the duct's K_d σ̇max².
TEST(HoverTrim, ACrossCurrentAtAPresetHeadingIsNotHoldable) {
  const PlantModel m = DefaultPlant();
  const double bound = RollTorqueBound(m, kDuctRateMax);
  EXPECT_NEAR(bound, 0.05 * 64.0, 1e-12);
  for (const double along : {0.0, 0.1, 0.2, 0.3}) {
    const HoldableCrossCurrent zero = LargestHoldableCrossCurrent(m, 0.0, along, 0.0);
    const HoldableCrossCurrent duct = LargestHoldableCrossCurrent(m, 0.0, along, bound);
    std::printf("along %.1f: largest cross %.2g / %.2g m/s (%s)\n", along, zero.cross_max, duct.cross_max,
                duct.reason.c_str());
    ASSERT_TRUE(zero.ok && duct.ok);
    EXPECT_LT(zero.cross_max, 1e-3);
    EXPECT_LT(duct.cross_max, 1e-3);
    EXPECT_NE(duct.reason.find("heading 0 deg"), std::string::npos) << duct.reason;
  }
  // The rolled branch at 0.2 m/s ahead, 0.0217 m/s across, from a start found by a multi-start.
  HoverTrimRequest q{.current_earth = CurrentAtHeading(0.0, 0.2, 0.0217), .use_guess = true};
  q.guess << DegToRad(12.1), DegToRad(-50.2), 2.0, DegToRad(-0.75), DegToRad(-15.6), -12.2;
  const HoverTrimResult h = FindHoverTrim(m, q);
  ASSERT_TRUE(h.ok) << h.reason;
  EXPECT_GT(std::abs(h.roll_torque), 2.0 * bound);
  // Its roll and yaw balances by hand (math.md §2, docs/linearization.md §1).
  const double W_Yc = m.buoyancy() * m.hull().metacentric_height, arm = m.hull().thrust_arm;
  const Vec3 t_b = ThrustAxisBody({h.delta_d, h.delta_r});
  EXPECT_NEAR(h.roll_torque * t_b.x(), W_Yc * std::cos(h.pitch) * std::sin(h.roll), 1e-8);
  EXPECT_NEAR(arm * h.thrust * t_b.z() + h.roll_torque * t_b.y(), 0.0, 1e-8);
  q.max_roll_torque = bound;
  const HoverTrimResult refused = FindHoverTrim(m, q);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.reason.find("roll torque"), std::string::npos) << refused.reason;
}

// The current enters VehicleDerivative as it enters the plant: one StepPlant of 10 µs in a current
// from a general moving state (the hull, and the propeller's axial speed through the water).
TEST(HoverTrim, TheDerivativeInACurrentAgreesWithOneShortStepOfThePlant) {
  PlantNumerics num;
  num.dt = 1e-5;
  EnvironmentParams env;
  env.current = Vec3(0.3, -0.05, 0.2);
  const PlantModel m = PlantModel::Build(HullParams{}, PropellerParams{}, DuctParams{}, DriveParams{}, env, num,
                                         WristModel::Build(WristParams{}));
  const Deflection d{DegToRad(6.0), DegToRad(-4.0)};
  PlantState s = MakeInitialState(m, InitialConditions{.heading = -0.4, .pitch = 0.08, .roll = 0.1});
  s.theta = SolveThrustIk(m.wrist(), d, 0.0, 0.0).theta;
  s.v_b = Vec3(0.4, -0.03, 0.06);
  s.w_b = Vec3(-0.02, 0.03, 0.05);
  s.prop_speed = 6.0;
  PlantScratch w = MakeScratch(m, s);
  VehicleState x = VehicleState::Zero();
  x.segment<3>(kXu) = s.v_b;
  x.segment<3>(kXp) = s.w_b;
  x[kXRoll] = 0.1;
  x[kXPitch] = 0.08;
  x[kXHeading] = -0.4;
  x[kXProp] = 6.0;
  const Vec3 v_r = s.v_b - s.q_0b.conjugate() * env.current;
  VehicleInput u;
  u << d.delta_d, d.delta_r, 6.0,
      -m.propeller().spin_direction * CalcPropeller(m, 6.0, v_r.dot(ThrustAxisBody(d))).torque;  // duct held
  const VehicleState f = VehicleDerivative(m, x, u, env.current);
  const VehicleState still = VehicleDerivative(m, x, u);
  const PlantState s0 = s;
  ActuatorCommand cmd;
  cmd.prop_speed = 6.0;
  ASSERT_EQ(StepPlant(m, cmd, s, w), StepStatus::kOk);
  const Vec3 dv = (s.v_b - s0.v_b) / num.dt, dw = (s.w_b - s0.w_b) / num.dt;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dv[i], f[kXu + i], 1e-4) << i;
    EXPECT_NEAR(dw[i], f[kXp + i], 1e-4) << i;
  }
  EXPECT_GT((f - still).segment<6>(kXu).cwiseAbs().maxCoeff(), 1e-2);  // the current matters here
  EXPECT_NEAR(-(s.p_0G.y() - s0.p_0G.y()) / num.dt, f[kXDepth], 1e-6);
}

// (4) Refusals name the limiting quantity.
TEST(HoverTrim, RefusesWithTheLimitingQuantity) {
  const PlantModel m = DefaultPlant();
  // 2.5 m/s from ahead needs T = d2x U² = 156 N, n = 25.2 rev/s, above propeller.max_speed = 25 rev/s.
  HoverTrimResult h = FindHoverTrim(m, {.current_earth = {-2.5, 0.0, 0.0}});
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("propeller.max_speed"), std::string::npos) << h.reason;
  h = FindHoverTrim(m, {.current_earth = CurrentAtHeading(0.0, 0.2, 0.05)});
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("heading 0 deg"), std::string::npos) << h.reason;
  h = FindHoverTrim(m, {.current_earth = {std::nan(""), 0.0, 0.0}});
  EXPECT_FALSE(h.ok);
  EXPECT_FALSE(h.reason.empty());
  // A flow from steeply below needs more than δd,max to hold the pitch.
  h = FindHoverTrim(m, {.current_earth = {-0.3, -0.3, 0.0}});
  EXPECT_FALSE(h.ok);
  std::printf("%s\n", h.reason.c_str());
}

}  // namespace
}  // namespace swan

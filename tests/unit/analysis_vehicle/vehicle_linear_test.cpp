// The linearised vehicle against hand values from the parameters (docs/linearization.md §3, §4).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "analysis_test_util.hpp"

namespace swan {
namespace {

using test::DefaultPlant;

TEST(VehicleLinear, EntriesAtCruiseMatchTheHandValues) {
  const PlantModel m = DefaultPlant();
  const HullParams h;
  const TrimResult t = FindTrim(m, {.speed = 1.0});
  ASSERT_TRUE(t.ok);
  const LinearModel lin = LinearizeVehicle(m, t.x, t.u);
  const double J_yaw = h.inertia.y() + h.added_inertia.y();    // 10 + 4.8
  const double J_pitch = h.inertia.z() + h.added_inertia.z();  // 10 + 4.8
  const double m_surge = h.mass + h.added_mass.x();            // 85.3
  // Yaw moment per radian of δr: |PG|·T = 0.6·25 = 15 N·m/rad (docs/guidance.md §2.2).
  EXPECT_NEAR(lin.B(kXq, kUDeltaR) * J_yaw, 0.6 * 25.0, 1e-6);
  // The yaw inertia the linearisation implies: |PG|·T / (∂q̇/∂δr) = 14.8 kg·m².
  EXPECT_NEAR(h.thrust_arm * t.thrust / lin.B(kXq, kUDeltaR), 14.8, 1e-6);
  // Pitch restoring W·Y_c = 80·9.81·0.02 = 15.70 N·m/rad, and the pitch moment per radian of δd.
  EXPECT_NEAR(lin.A(kXr, kXPitch) * J_pitch, -80.0 * 9.81 * 0.02, 1e-6);
  EXPECT_NEAR(lin.B(kXr, kUDeltaD) * J_pitch, -0.6 * 25.0, 1e-6);
  // Surge damping 2·d2x·U and the thrust per rev/s 2 ρ D⁴ K_T n.
  EXPECT_NEAR(lin.A(kXu, kXu) * m_surge, -2.0 * 25.0 * 1.0, 1e-6);
  EXPECT_NEAR(lin.A(kXu, kXProp) * m_surge, 2.0 * 1025.0 * std::pow(0.2, 4) * 0.15 * t.prop_speed, 1e-6);
  // Kinematics: heading' = q, pitch' = r, depth' = −U·pitch at level flight.
  EXPECT_NEAR(lin.A(kXHeading, kXq), 1.0, 1e-9);
  EXPECT_NEAR(lin.A(kXPitch, kXr), 1.0, 1e-9);
  EXPECT_NEAR(lin.A(kXDepth, kXPitch), -1.0, 1e-8);
  // Sway–yaw coupling through the rigid-body Coriolis term: ẇ ∋ m u q / (m + Z).
  EXPECT_NEAR(lin.A(kXw, kXq), h.mass * 1.0 / (h.mass + h.added_mass.z()), 1e-6);
  EXPECT_NEAR(lin.A(kXProp, kXProp), -1.0 / 0.1, 1e-9);
}

TEST(VehicleLinear, StepStudyConvergesAsTheStepHalves) {
  const PlantModel m = DefaultPlant();
  const HullParams hp;
  for (double U : {0.3, 1.0, 2.0}) {
    const TrimResult t = FindTrim(m, {.speed = U});
    StepStudy st;
    const double h = 1e-5;
    (void)LinearizeVehicleWithStudy(m, t.x, t.u, st, h);
    std::printf("U %.1f: max|A| %.4g, change h->h/2 %.3g, h/2->h/4 %.3g; max|B| %.4g, changes %.3g, %.3g\n", U,
                st.max_abs_A, st.change_A_half, st.change_A_quarter, st.max_abs_B, st.change_B_half,
                st.change_B_quarter);
    // The damping x|x| is C1 but not C2 at zero rate: there the central difference is d2·step/M
    // instead of 0, first order in the step. The largest such slope is d2y/(m + Y) (heave), so the
    // change from h to h/2 is that times h/2 and halves with the step; the smooth entries change
    // far less (second order).
    const double kink = hp.d2y / (hp.mass + hp.added_mass.y());
    EXPECT_NEAR(st.change_A_half, kink * 0.5 * h, 0.01 * kink * 0.5 * h) << U;
    EXPECT_NEAR(st.change_A_quarter, kink * 0.25 * h, 0.01 * kink * 0.25 * h) << U;
    EXPECT_LT(st.change_B_half, 1e-7 * st.max_abs_B) << U;
    EXPECT_LT(st.change_B_quarter, 1e-7 * st.max_abs_B) << U;
  }
}

std::vector<Mode> ModesNamed(const std::vector<Mode>& modes, const std::string& name) {
  std::vector<Mode> out;
  for (const Mode& m : modes)
    if (m.name == name) out.push_back(m);
  return out;
}

TEST(VehicleLinear, ModesCarryTheirHandEigenvalues) {
  const PlantModel m = DefaultPlant();
  const HullParams h;
  const double U = 1.0;
  const std::vector<Mode> modes = VehicleModes(test::LevelLinearModel(m, U));
  ASSERT_EQ(modes.size(), 11u);
  // Surge: −2 d2x U/(m + X) = −0.586 1/s; propeller lag −1/τ_n = −10 1/s.
  const std::vector<Mode> surge = ModesNamed(modes, "surge");
  ASSERT_EQ(surge.size(), 1u);
  EXPECT_NEAR(surge[0].eigenvalue.real(), -2.0 * h.d2x * U / (h.mass + h.added_mass.x()), 1e-6);
  const std::vector<Mode> prop = ModesNamed(modes, "propeller");
  ASSERT_EQ(prop.size(), 1u);
  EXPECT_NEAR(prop[0].eigenvalue.real(), -10.0, 1e-6);
  // Roll: (J_xx + K) s² + k1 s + W Y_c = 0.
  const double Jx = h.inertia.x() + h.added_inertia.x(), WYc = h.mass * 9.81 * h.metacentric_height;
  const std::complex<double> roll_hand =
      (-h.roll_damping_linear +
       std::sqrt(std::complex<double>(h.roll_damping_linear * h.roll_damping_linear - 4.0 * Jx * WYc))) /
      (2.0 * Jx);
  const std::vector<Mode> roll = ModesNamed(modes, "roll");
  ASSERT_EQ(roll.size(), 2u);
  EXPECT_NEAR(std::abs(roll[1].eigenvalue - roll_hand), 0.0, 1e-6);
  // Heave/pitch and sway/yaw: 4 each (with the depth and heading integrators).
  EXPECT_EQ(ModesNamed(modes, "heave/pitch").size(), 4u);
  EXPECT_EQ(ModesNamed(modes, "sway/yaw").size(), 3u);
}

}  // namespace
}  // namespace swan

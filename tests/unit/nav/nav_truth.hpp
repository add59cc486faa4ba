#pragma once
// A self-contained truth and sensor generator for the navigation-filter tests. The truth obeys
// the filter's own discrete model (docs/navigation.md) plus its process noise, at dt = 0.01 s:
//   e_{k+1} = e_k + dt T(e_k) w_k                      (Euler angles, Y–Z–X)
//   b_{k+1} = b_k + N(0, σ_b² dt)                       (gyro bias)
//   p_{k+1} = p_k + dt (R(e_k) v_k + c_k)
//   v_{k+1} = v_k + dt M⁻¹ (F_k − d∘v_k∘|v_k| − w_k × (M∘v_k)) + N(0, q_a dt)
//   c_{k+1} = c_k + N(0, q_c dt)
// and the sensors of NavSensorSpec: at step k+1 the gyro w_k + b_k + noise (the mean rate over the
// step), AHRS angles e_{k+1} + noise; DVL every 20 steps, depth every 10, a fix of p_j every 100
// steps, delivered `fix_latency_steps` later with t = t_j. The trajectory turns (heading rate up to
// ~0.2 rad/s), pitches ±12°, rolls ±3°, and changes speed (surge force 20–60 N).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/common/signals.hpp"
#include "swan/nav/nav_params.hpp"

namespace swan::navtest {

struct TruthConfig {
  std::uint64_t seed{1};
  double duration{120.0};     // [s]
  int fix_latency_steps{50};  // 0.5 s
  int fix_every{100};
  int dvl_every{20};
  int depth_every{10};
  Vec3 current0{0.25, 0.0, -0.15};
  double dvl_drop_start{-1.0}, dvl_drop_end{-1.0};  // DVL silent in [start, end) [s]
  int outlier_fix{-1};                              // index (1, 2, ...) of the fix to corrupt
  Vec3 outlier_offset{20.0, 0.0, 0.0};
  bool process_noise{true};
  Vec3 p0{0.0, -10.0, 0.0};
};

struct TruthState {
  Vec3 e{Vec3::Zero()};  // heading, pitch, roll
  Vec3 b{Vec3::Zero()};  // gyro bias
  Vec3 p{Vec3::Zero()};
  Vec3 v{Vec3::Zero()};  // water velocity, body
  Vec3 c{Vec3::Zero()};  // current, world
};

struct TruthStep {
  NavSamples s;
  NavInput u;
  TruthState x;  // truth at s.t
};

struct TruthRun {
  static constexpr double kDt = 0.01;
  TruthState x0;
  std::vector<TruthStep> steps;  // steps[k] is at t = (k + 1) dt
};

inline Vec3 EulerRates(const Vec3& e, const Vec3& w) {
  const double cp = std::cos(e[1]), sp = std::sin(e[1]), cr = std::cos(e[2]), sr = std::sin(e[2]);
  const double a = w.y() * cr - w.z() * sr, b = w.y() * sr + w.z() * cr;
  return {a / cp, b, w.x() - sp / cp * a};
}

inline Vec3 BodyRates(const Vec3& e, const Vec3& ed) {  // docs/conventions.md
  const double cp = std::cos(e[1]), sp = std::sin(e[1]), cr = std::cos(e[2]), sr = std::sin(e[2]);
  return {ed[2] + ed[0] * sp, ed[0] * cp * cr + ed[1] * sr, -ed[0] * cp * sr + ed[1] * cr};
}

inline TruthRun MakeTruth(const TruthConfig& cfg, const NavParams& par = {}, const NavSensorSpec& spec = {},
                          const NavVehicleModel& model = {}) {
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto n3 = [&](double s) { return Vec3(s * n01(rng), s * n01(rng), s * n01(rng)); };
  const double dt = TruthRun::kDt;
  const double ph0 = kTwoPi * u01(rng), ph1 = kTwoPi * u01(rng), ph2 = kTwoPi * u01(rng), ph3 = kTwoPi * u01(rng);
  const Vec3 M = Vec3::Constant(model.mass) + model.added_mass;
  const double qa = par.model_accel_noise * par.model_accel_noise, qc = par.current_walk * par.current_walk;
  const double sb =
      std::sqrt(spec.gyro_bias_walk * spec.gyro_bias_walk + std::pow(DegToRad(par.gyro_bias_walk_deg_s), 2));

  TruthRun run;
  TruthState x;
  x.e = Vec3(WrapPi(kTwoPi * u01(rng)), 0.0, 0.0);
  x.b = n3(DegToRad(par.initial_gyro_bias_sigma_deg_s));
  x.p = cfg.p0;
  x.v = Vec3(1.2, 0.0, 0.0);
  x.c = cfg.current0;
  run.x0 = x;
  const int n = static_cast<int>(std::lround(cfg.duration / dt));
  run.steps.resize(static_cast<std::size_t>(n));
  std::vector<Vec3> fix_value(static_cast<std::size_t>(n + 1), Vec3::Zero());
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    // Commanded motion: Euler rates that turn and track a pitch/roll profile.
    const Vec3 ed(0.12 * std::sin(kTwoPi * t / 50.0 + ph0) + 0.06 * std::sin(kTwoPi * t / 13.0 + ph1),
                  0.5 * (0.2 * std::sin(kTwoPi * t / 40.0 + ph2) - x.e[1]),
                  0.5 * (0.05 * std::sin(kTwoPi * t / 23.0 + ph3) - x.e[2]));
    const Vec3 w = BodyRates(x.e, ed);
    const Vec3 F(40.0 + 20.0 * std::sin(kTwoPi * t / 70.0 + ph1), 5.0 * std::sin(kTwoPi * t / 30.0 + ph2),
                 8.0 * std::sin(kTwoPi * t / 45.0 + ph3));
    const Vec3 gyro = w + x.b + n3(spec.gyro_sigma);
    // Truth step.
    const Mat3 R = RotationFromEuler({x.e[0], x.e[1], x.e[2]});
    const Vec3 acc =
        (F - model.drag.cwiseProduct(x.v).cwiseProduct(x.v.cwiseAbs()) - w.cross(M.cwiseProduct(x.v))).cwiseQuotient(M);
    TruthState y = x;
    y.p = x.p + dt * (R * x.v + x.c);
    y.v = x.v + dt * acc;
    y.e = x.e + dt * EulerRates(x.e, w);
    if (cfg.process_noise) {
      y.v += n3(std::sqrt(qa * dt));
      y.c += n3(std::sqrt(qc * dt));
      y.b += n3(sb * std::sqrt(dt));
    }
    x = y;
    // Sensors at t_{k+1}.
    TruthStep& st = run.steps[static_cast<std::size_t>(k)];
    const int j = k + 1;
    const double tj = j * dt;
    st.s.t = tj;
    st.u.thrust_force_b = F;
    st.x = x;
    st.s.ahrs.fresh = true;
    st.s.ahrs.t = tj;
    st.s.ahrs.heading = WrapPi(x.e[0] + spec.heading_sigma * n01(rng));
    st.s.ahrs.pitch = x.e[1] + spec.pitch_sigma * n01(rng);
    st.s.ahrs.roll = WrapPi(x.e[2] + spec.roll_sigma * n01(rng));
    st.s.ahrs.gyro = gyro;
    const Mat3 Rj = RotationFromEuler({x.e[0], x.e[1], x.e[2]});
    const Vec3 dvl = x.v + Rj.transpose() * x.c + n3(spec.dvl_sigma);  // drawn always: same sequence with dropouts
    if (j % cfg.dvl_every == 0 && !(tj >= cfg.dvl_drop_start && tj < cfg.dvl_drop_end)) {
      st.s.dvl = {true, tj, dvl};
    }
    const double depth = -x.p.y() + spec.depth_sigma * n01(rng);
    if (j % cfg.depth_every == 0) st.s.depth = {true, tj, depth};
    const Vec3 fix = x.p + n3(spec.fix_sigma);
    if (j % cfg.fix_every == 0) {
      fix_value[static_cast<std::size_t>(j)] = fix;
      if (j / cfg.fix_every == cfg.outlier_fix) fix_value[static_cast<std::size_t>(j)] += cfg.outlier_offset;
    }
  }
  for (int k = 0; k < n; ++k) {
    const int jd = k + 1 - cfg.fix_latency_steps;  // the step the fix delivered now describes
    if (jd >= 1 && jd % cfg.fix_every == 0) {
      TruthStep& st = run.steps[static_cast<std::size_t>(k)];
      st.s.fix = {true, jd * dt, fix_value[static_cast<std::size_t>(jd)]};
    }
  }
  return run;
}

/// Errors of the filter against the truth: attitude (heading wrapped), position, water velocity,
/// current, in the filter's state order.
inline Vec3 AttitudeError(const Vec6& xa, const TruthState& x) {
  return {WrapPi(xa[0] - x.e[0]), xa[1] - x.e[1], WrapPi(xa[2] - x.e[2])};
}

inline NavigationState GuessFromTruth(const TruthState& x) {
  NavigationState g;
  g.p_0G = x.p;
  g.v_water_b = x.v;
  g.current_0 = x.c;
  g.heading = x.e[0];
  g.pitch = x.e[1];
  g.roll = x.e[2];
  return g;
}

}  // namespace swan::navtest

// Cascaded attitude / translational EKF with fix-latency replay (docs/navigation.md).
#include "swan/nav/navigation_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swan/common/angles.hpp"

namespace swan {
namespace {

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }
bool NonNegativeFinite(double x) { return std::isfinite(x) && x >= 0.0; }

void ValidateSpec(const NavSensorSpec& s) {
  const bool ok = PositiveFinite(s.heading_sigma) && PositiveFinite(s.pitch_sigma) && PositiveFinite(s.roll_sigma) &&
                  NonNegativeFinite(s.gyro_sigma) && NonNegativeFinite(s.gyro_bias_walk) &&
                  PositiveFinite(s.ahrs_rate) && PositiveFinite(s.dvl_sigma) && PositiveFinite(s.depth_sigma) &&
                  PositiveFinite(s.fix_sigma) && NonNegativeFinite(s.fix_latency_max) && s.fix_latency_max <= 60.0 &&
                  s.ahrs_rate <= 10000.0;
  if (!ok)
    throw std::invalid_argument(
        "NavSensorSpec: sigmas must be finite and > 0 (gyro terms >= 0), 0 < ahrs_rate <= 10 kHz, 0 <= fix_latency_max "
        "<= 60 s");
}

void ValidateModel(const NavVehicleModel& m) {
  bool ok = PositiveFinite(m.mass);
  for (int i = 0; i < 3; ++i) ok = ok && NonNegativeFinite(m.added_mass[i]) && NonNegativeFinite(m.drag[i]);
  if (!ok)
    throw std::invalid_argument("NavVehicleModel: mass must be finite and > 0, added mass and drag finite and >= 0");
}

void SymmetrizeInPlace(NavMat9& P) {
  for (int i = 0; i < 9; ++i) {
    for (int j = i + 1; j < 9; ++j) {
      const double m = 0.5 * (P(i, j) + P(j, i));
      P(i, j) = m;
      P(j, i) = m;
    }
  }
}

Mat3 Symmetric(const Mat3& A) {
  Mat3 S;
  for (int i = 0; i < 3; ++i) {
    S(i, i) = A(i, i);
    for (int j = i + 1; j < 3; ++j) S(i, j) = S(j, i) = 0.5 * (A(i, j) + A(j, i));
  }
  return S;
}

/// x += K ν, P −= K (P Hᵀ)ᵀ with K = P Hᵀ S⁻¹, for a 3-dimensional measurement.
void Apply3(NavVec9& x, NavMat9& P, const Eigen::Matrix<double, 9, 3>& PHt, const Mat3& S_inv, const Vec3& nu) {
  const Eigen::Matrix<double, 9, 3> K = PHt * S_inv;
  x.noalias() += K * nu;
  P.noalias() -= K * PHt.transpose();
  SymmetrizeInPlace(P);
}

}  // namespace

NavigationFilter::NavigationFilter(const NavParams& params, const NavSensorSpec& spec, const NavVehicleModel& model)
    : params_(params), spec_(spec), model_(model) {
  std::vector<Violation> bad;
  CheckNavParams(params, bad);
  if (!bad.empty()) throw ConfigError("", std::move(bad));
  ValidateSpec(spec);
  ValidateModel(model);
  mass_total_ = Vec3::Constant(model.mass) + model.added_mass;
  mass_inv_ = mass_total_.cwiseInverse();
  q_accel_ = params.model_accel_noise * params.model_accel_noise;
  q_current_ = params.current_walk * params.current_walk;
  const double extra_bias = DegToRad(params.gyro_bias_walk_deg_s);
  q_bias_ = spec.gyro_bias_walk * spec.gyro_bias_walk + extra_bias * extra_bias;
  gyro_var_ = spec.gyro_sigma * spec.gyro_sigma;
  r_ahrs_ = Vec3(spec.heading_sigma * spec.heading_sigma, spec.pitch_sigma * spec.pitch_sigma,
                 spec.roll_sigma * spec.roll_sigma);
  gate1_ = ChiSquareQuantile(params.gate_probability, 1);
  gate3_ = ChiSquareQuantile(params.gate_probability, 3);
  const double horizon = std::max(params.max_fix_latency, spec.fix_latency_max);
  cap_ = static_cast<int>(std::ceil(horizon * spec.ahrs_rate * 1.5)) + 4;
  ring_.resize(static_cast<std::size_t>(cap_));
  out_.health = kNavNotInitialised;
}

// ---- attitude filter --------------------------------------------------------------------------

void NavigationFilter::CacheAttitude() {
  xa_[0] = WrapPi(xa_[0]);
  sh_ = std::sin(xa_[0]);
  ch_ = std::cos(xa_[0]);
  sp_ = std::sin(xa_[1]);
  cp_ = std::cos(xa_[1]);
  sr_ = std::sin(xa_[2]);
  cr_ = std::cos(xa_[2]);
  // R_0b = Ry(heading) Rz(pitch) Rx(roll), docs/conventions.md.
  R_ << ch_ * cp_, -ch_ * sp_ * cr_ + sh_ * sr_, ch_ * sp_ * sr_ + sh_ * cr_,  //
      sp_, cp_ * cr_, -cp_ * sr_,                                              //
      -sh_ * cp_, sh_ * sp_ * cr_ + ch_ * sr_, -sh_ * sp_ * sr_ + ch_ * cr_;
}

void NavigationFilter::InitAttitude(const AhrsSample& a) {
  xa_ << a.heading, a.pitch, a.roll, 0.0, 0.0, 0.0;
  Pa_.setZero();
  Pa_.diagonal().head<3>() = r_ahrs_;
  const double sb = DegToRad(params_.initial_gyro_bias_sigma_deg_s);
  Pa_.diagonal().tail<3>().setConstant(sb * sb);
  att_init_ = true;
  CacheAttitude();
}

void NavigationFilter::PredictAttitude(double dt, const Vec3& w) {
  // Euler-angle kinematics of the Y–Z–X convention: φ' = a / cos ψ, ψ' = b, ϑ' = p − tan ψ · a,
  // a = q cos ϑ − r sin ϑ, b = q sin ϑ + r cos ϑ.
  const double c = std::max(cp_, 1e-3);  // keeps T finite at gimbal lock (never reached in service)
  const double ic = 1.0 / c, tp = sp_ * ic;
  const double a = w.y() * cr_ - w.z() * sr_, b = w.y() * sr_ + w.z() * cr_;
  Mat3 T;                         // ∂ė/∂w
  T << 0.0, cr_ * ic, -sr_ * ic,  //
      0.0, sr_, cr_,              //
      1.0, -tp * cr_, tp * sr_;
  Mat3 Fee = Mat3::Identity();  // I + dt ∂ė/∂e (no dependence on heading)
  Fee(0, 1) += dt * a * sp_ * ic * ic;
  Fee(0, 2) += -dt * b * ic;
  Fee(1, 2) += dt * a;
  Fee(2, 1) += -dt * a * ic * ic;
  Fee(2, 2) += dt * tp * b;
  const Mat3 Feb = -dt * T;
  xa_[0] += dt * a * ic;
  xa_[1] += dt * b;
  xa_[2] += dt * (w.x() - tp * a);

  const Mat3 Pee = Pa_.topLeftCorner<3, 3>(), Peb = Pa_.topRightCorner<3, 3>(), Pbb = Pa_.bottomRightCorner<3, 3>();
  const Mat3 X = Fee * Pee + Feb * Peb.transpose();
  const Mat3 Y = Fee * Peb + Feb * Pbb;
  const Mat3 new_ee =
      Symmetric(X * Fee.transpose() + Y * Feb.transpose() + (gyro_var_ * dt * dt) * (T * T.transpose()));
  Pa_.topLeftCorner<3, 3>() = new_ee;
  Pa_.topRightCorner<3, 3>() = Y;
  Pa_.bottomLeftCorner<3, 3>() = Y.transpose();
  Pa_.diagonal().tail<3>().array() += q_bias_ * dt;
}

void NavigationFilter::UpdateAhrs(const AhrsSample& s) {
  const Vec3 nu(WrapPi(s.heading - xa_[0]), s.pitch - xa_[1], WrapPi(s.roll - xa_[2]));
  Mat3 S = Pa_.topLeftCorner<3, 3>();
  S.diagonal() += r_ahrs_;
  const Mat3 S_inv = S.inverse();
  nis_.ahrs = nu.dot(S_inv * nu);
  ++nis_.ahrs_count;
  const Eigen::Matrix<double, 6, 3> PHt = Pa_.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> K = PHt * S_inv;
  xa_.noalias() += K * nu;
  Pa_.noalias() -= K * PHt.transpose();
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) Pa_(i, j) = Pa_(j, i) = 0.5 * (Pa_(i, j) + Pa_(j, i));
  }
}

// ---- translational filter ---------------------------------------------------------------------

double NavigationFilter::AccelNoiseDensitySquared(double ground_speed) const {
  const double rest = params_.model_accel_noise_at_rest;
  if (rest <= 0.0) return q_accel_;
  // At rest over ground the model (thrust against drag, no turn) is close to the vehicle, so the
  // water velocity may follow it more and each DVL ping less (docs/navigation.md §7).
  const double share = std::min(1.0, ground_speed * ground_speed / (params_.rest_speed * params_.rest_speed));
  const double density = rest + (params_.model_accel_noise - rest) * share;
  return density * density;
}

void NavigationFilter::PredictTranslation(NavVec9& x, NavMat9& P, const Mat3& R, const Vec3& w, const Vec3& force,
                                          double dt) const {
  // ṗ = R v_w + c;  (m + a) ∘ v̇_w = F − d ∘ v_w ∘ |v_w| − w × ((m + a) ∘ v_w);  ċ = 0.
  const Vec3 v = x.segment<3>(3), c = x.segment<3>(6);
  const double q_accel = AccelNoiseDensitySquared((R * v + c).norm());
  const Vec3 Mv = mass_total_.cwiseProduct(v);
  const Vec3 absv = v.cwiseAbs();
  const Vec3 acc = mass_inv_.cwiseProduct(force - model_.drag.cwiseProduct(v).cwiseProduct(absv) - w.cross(Mv));
  x.segment<3>(0) += dt * (R * v + c);
  x.segment<3>(3) += dt * acc;

  // Fvv = I + dt (−diag(1/M) [w]× diag(M) − diag(2 d |v| / M)).
  Mat3 Fvv;
  Fvv << 1.0 - dt * 2.0 * model_.drag[0] * absv[0] * mass_inv_[0], dt * mass_inv_[0] * w.z() * mass_total_[1],
      -dt * mass_inv_[0] * w.y() * mass_total_[2],  //
      -dt * mass_inv_[1] * w.z() * mass_total_[0], 1.0 - dt * 2.0 * model_.drag[1] * absv[1] * mass_inv_[1],
      dt * mass_inv_[1] * w.x() * mass_total_[2],  //
      dt * mass_inv_[2] * w.y() * mass_total_[0], -dt * mass_inv_[2] * w.x() * mass_total_[1],
      1.0 - dt * 2.0 * model_.drag[2] * absv[2] * mass_inv_[2];

  // P ← F P Fᵀ + Q with F = [I, R dt, I dt; 0, Fvv, 0; 0, 0, I], block by block.
  const Mat3 A = P.block<3, 3>(0, 0), B = P.block<3, 3>(0, 3), C = P.block<3, 3>(0, 6);
  const Mat3 D = P.block<3, 3>(3, 3), E = P.block<3, 3>(3, 6), G = P.block<3, 3>(6, 6);
  const Mat3 Rdt = dt * R;
  const Mat3 Xpp = A + Rdt * B.transpose() + dt * C.transpose();
  const Mat3 Xpv = B + Rdt * D + dt * E.transpose();
  const Mat3 Xpc = C + Rdt * E + dt * G;
  const Mat3 Ppp = Symmetric(Xpp + Xpv * Rdt.transpose() + dt * Xpc);
  const Mat3 Ppv = Xpv * Fvv.transpose();
  Mat3 Pvv = Symmetric(Fvv * D * Fvv.transpose());
  Pvv.diagonal().array() += q_accel * dt;
  const Mat3 Pvc = Fvv * E;
  P.block<3, 3>(0, 0) = Ppp;
  P.block<3, 3>(0, 3) = Ppv;
  P.block<3, 3>(3, 0) = Ppv.transpose();
  P.block<3, 3>(0, 6) = Xpc;
  P.block<3, 3>(6, 0) = Xpc.transpose();
  P.block<3, 3>(3, 3) = Pvv;
  P.block<3, 3>(3, 6) = Pvc;
  P.block<3, 3>(6, 3) = Pvc.transpose();
  P.diagonal().tail<3>().array() += q_current_ * dt;
}

bool NavigationFilter::UpdateDvl(NavVec9& x, NavMat9& P, const Mat3& R, const Vec3& z, Gate g, double* nis) const {
  // z = v_w + Rᵀ c:  H = [0, I, Rᵀ].
  const Vec3 nu = z - x.segment<3>(3) - R.transpose() * x.segment<3>(6);
  const double r = spec_.dvl_sigma * spec_.dvl_sigma;
  auto gain_terms = [&](Eigen::Matrix<double, 9, 3>& PHt, Mat3& S) {
    PHt = P.middleCols<3>(3) + P.middleCols<3>(6) * R;
    S = PHt.middleRows<3>(3) + R.transpose() * PHt.middleRows<3>(6);
    S = Symmetric(S);
    S.diagonal().array() += r;
  };
  Eigen::Matrix<double, 9, 3> PHt;
  Mat3 S;
  gain_terms(PHt, S);
  Mat3 S_inv = S.inverse();
  const double d2 = nu.dot(S_inv * nu);
  if (nis != nullptr) *nis = d2;
  if (g == Gate::kTest && d2 > gate3_) return false;
  if (g == Gate::kForce) {
    P.block<3, 3>(3, 3) += nu * nu.transpose();  // NIS < 1 afterwards (Sherman–Morrison)
    gain_terms(PHt, S);
    S_inv = S.inverse();
  }
  Apply3(x, P, PHt, S_inv, nu);
  return true;
}

bool NavigationFilter::UpdateDepth(NavVec9& x, NavMat9& P, double z, Gate g, double* nis) const {
  // z = −p_y:  H = −e_2.
  const double nu = z + x[1];
  const double r = spec_.depth_sigma * spec_.depth_sigma;
  double s = P(1, 1) + r;
  const double d2 = nu * nu / s;
  if (nis != nullptr) *nis = d2;
  if (g == Gate::kTest && d2 > gate1_) return false;
  if (g == Gate::kForce) {
    P(1, 1) += nu * nu;
    s = P(1, 1) + r;
  }
  const NavVec9 PHt = -P.col(1);
  const NavVec9 K = PHt / s;
  x.noalias() += K * nu;
  P.noalias() -= K * PHt.transpose();
  SymmetrizeInPlace(P);
  return true;
}

bool NavigationFilter::UpdateFix(NavVec9& x, NavMat9& P, const Vec3& z, Gate g, double* nis) const {
  // z = p_0G:  H = [I, 0, 0].
  const Vec3 nu = z - x.head<3>();
  const double r = spec_.fix_sigma * spec_.fix_sigma;
  Mat3 S = P.topLeftCorner<3, 3>();
  S.diagonal().array() += r;
  Mat3 S_inv = S.inverse();
  const double d2 = nu.dot(S_inv * nu);
  if (nis != nullptr) *nis = d2;
  if (g == Gate::kTest && d2 > gate3_) return false;
  if (g == Gate::kForce) {
    P.topLeftCorner<3, 3>() += nu * nu.transpose();
    S = P.topLeftCorner<3, 3>();
    S.diagonal().array() += r;
    S_inv = S.inverse();
  }
  const Eigen::Matrix<double, 9, 3> PHt = P.leftCols<3>();
  Apply3(x, P, PHt, S_inv, nu);
  return true;
}

// ---- initialisation ---------------------------------------------------------------------------

bool NavigationFilter::TryInitTranslation(const NavSamples& s) {
  if (!att_init_ || !s.fix.fresh) return false;
  const double lat = std::max(0.0, s.t - s.fix.t);
  const double sc = params_.initial_current_sigma, sc2 = sc * sc;
  xt_.setZero();
  Pt_.setZero();
  if (have_dvl_) {  // v_w = v_dvl − Rᵀ c with c = 0 ± σ_c
    xt_.segment<3>(3) = last_dvl_;
    Pt_.block<3, 3>(3, 3) = Mat3::Identity() * (spec_.dvl_sigma * spec_.dvl_sigma + sc2);
    Pt_.block<3, 3>(3, 6) = -sc2 * R_.transpose();
    Pt_.block<3, 3>(6, 3) = -sc2 * R_;
  } else {
    Pt_.block<3, 3>(3, 3) = Mat3::Identity() * (params_.initial_velocity_sigma * params_.initial_velocity_sigma);
  }
  Pt_.block<3, 3>(6, 6) = Mat3::Identity() * sc2;
  // The fix describes t − lat: carry it forward with the velocity known now, and widen its sigma by
  // what that velocity's uncertainty adds over the latency.
  const double sv = have_dvl_ ? spec_.dvl_sigma + sc : params_.initial_velocity_sigma;
  xt_.head<3>() = s.fix.p_0G + lat * (R_ * xt_.segment<3>(3));
  Pt_.block<3, 3>(0, 0) = Mat3::Identity() * (spec_.fix_sigma * spec_.fix_sigma + lat * lat * sv * sv);
  if (have_depth_) {
    xt_[1] = -last_depth_;
    Pt_(1, 1) = spec_.depth_sigma * spec_.depth_sigma;
  }
  trans_init_ = true;
  t_dvl_ = t_depth_ = t_fix_ = s.t;
  PushStep();
  Step& rec = StepAt(0);
  rec.t = s.t;
  rec.dt = 0.0;
  rec.R_post = R_;
  rec.x = xt_;
  rec.P = Pt_;
  return true;
}

void NavigationFilter::Reset(const NavigationState& g, double t, const Vec3& gyro_bias) {
  auto pick = [](double sigma, double fallback) { return sigma > 0.0 ? sigma : fallback; };
  xa_ << g.heading, g.pitch, g.roll, gyro_bias;
  Pa_.setZero();
  Pa_(0, 0) = std::pow(pick(g.sigma_attitude[0], params_.initial_heading_sigma), 2);
  Pa_(1, 1) = std::pow(pick(g.sigma_attitude[1], params_.initial_tilt_sigma), 2);
  Pa_(2, 2) = std::pow(pick(g.sigma_attitude[2], params_.initial_tilt_sigma), 2);
  const double sb = DegToRad(params_.initial_gyro_bias_sigma_deg_s);
  Pa_.diagonal().tail<3>().setConstant(sb * sb);
  att_init_ = true;
  CacheAttitude();
  gyro_ = g.w_b + gyro_bias;
  xt_ << g.p_0G, g.v_water_b, g.current_0;
  Pt_.setZero();
  for (int i = 0; i < 3; ++i) {
    Pt_(i, i) = std::pow(pick(g.sigma_p[i], params_.initial_position_sigma), 2);
    Pt_(3 + i, 3 + i) = std::pow(pick(g.sigma_v[i], params_.initial_velocity_sigma), 2);
    Pt_(6 + i, 6 + i) = std::pow(pick(g.sigma_current[i], params_.initial_current_sigma), 2);
  }
  trans_init_ = true;
  count_ = 0;
  head_ = -1;
  PushStep();
  Step& rec = StepAt(0);
  rec.t = t;
  rec.dt = 0.0;
  rec.R_post = R_;
  rec.x = xt_;
  rec.P = Pt_;
  t_ = t;
  started_ = true;
  t_ahrs_ = t_dvl_ = t_depth_ = t_fix_ = t;
  dvl_reject_run_ = depth_reject_run_ = fix_reject_run_ = 0;
  dvl_rejected_ = fix_rejected_ = false;
  Output(t);
}

// ---- the loop ---------------------------------------------------------------------------------

const NavigationState& NavigationFilter::Update(const NavSamples& s, const NavInput& u) {
  if (!started_) {
    started_ = true;
    t_ = s.t;
    t_ahrs_ = t_dvl_ = t_depth_ = t_fix_ = s.t;
  }
  const double dt = std::max(0.0, s.t - t_);
  if (s.ahrs.fresh) {
    gyro_ = s.ahrs.gyro;
    t_ahrs_ = s.t;
  }
  const Mat3 R_prev = R_;
  const Vec3 w = gyro_ - xa_.tail<3>();
  if (!att_init_) {
    if (s.ahrs.fresh) InitAttitude(s.ahrs);
  } else {
    PredictAttitude(dt, w);
    if (s.ahrs.fresh) UpdateAhrs(s.ahrs);
    CacheAttitude();
  }

  if (trans_init_) {
    PredictTranslation(xt_, Pt_, R_prev, w, u.thrust_force_b, dt);
    PushStep();
    Step& rec = StepAt(0);
    rec.t = s.t;
    rec.dt = dt;
    rec.R_post = R_;
    rec.w = w;
    rec.force = u.thrust_force_b;
    if (s.dvl.fresh) ProcessDvl(s.dvl, rec);
    if (s.depth.fresh) ProcessDepth(s.depth, rec);
    rec.x = xt_;
    rec.P = Pt_;
    if (s.fix.fresh) ProcessFix(s.fix, s.t);
  } else {
    if (s.dvl.fresh) {
      have_dvl_ = true;
      last_dvl_ = s.dvl.v_b;
    }
    if (s.depth.fresh) {
      have_depth_ = true;
      last_depth_ = s.depth.depth;
    }
    TryInitTranslation(s);
  }
  t_ = s.t;
  Output(s.t);
  return out_;
}

void NavigationFilter::Output(double t) {
  NavigationState& o = out_;
  o.heading = xa_[0];
  o.pitch = xa_[1];
  o.roll = xa_[2];
  o.w_b = gyro_ - xa_.tail<3>();
  o.sigma_attitude = Pa_.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
  std::uint32_t h = 0;
  if (trans_init_) {
    o.p_0G = xt_.head<3>();
    o.v_water_b = xt_.segment<3>(3);
    o.current_0 = xt_.segment<3>(6);
    o.v_b = o.v_water_b + R_.transpose() * o.current_0;
    // Cov(v_w + Rᵀ c) = Pvv + Pvc R + Rᵀ Pcv + Rᵀ Pcc R (diagonal only).
    const Mat3 PvcR = Pt_.block<3, 3>(3, 6) * R_;
    const Mat3 PccR = Pt_.block<3, 3>(6, 6) * R_;
    for (int i = 0; i < 3; ++i) {
      const double var = Pt_(3 + i, 3 + i) + 2.0 * PvcR(i, i) + R_.col(i).dot(PccR.col(i));
      o.sigma_v[i] = std::sqrt(std::max(var, 0.0));
    }
    o.sigma_p = Pt_.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    o.sigma_current = Pt_.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
  }
  if (!initialised()) h |= kNavNotInitialised;
  const double stale = params_.stale_time;
  if (t - t_ahrs_ > stale) h |= kNavAhrsStale;
  if (t - t_dvl_ > stale) h |= kNavDvlStale;
  if (t - t_depth_ > stale) h |= kNavDepthStale;
  if (t - t_fix_ > stale) h |= kNavFixStale;
  if (fix_rejected_) h |= kNavFixRejected;
  if (dvl_rejected_) h |= kNavDvlRejected;
  o.health = h;
}

}  // namespace swan

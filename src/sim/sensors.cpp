// Sensor noise, bias and encoder quantisation (docs/sensors.md).
#include "swan/sim/sensors.hpp"

#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/common/bounds_check.hpp"

namespace swan {
namespace {

/// Folds a pitch outside [−π/2, π/2] back into it; returns true when heading and roll must turn
/// by π to describe the same attitude ((φ, ψ, ϑ) and (φ+π, π−ψ, ϑ+π) are one rotation for the
/// Y–Z–X convention).
bool FoldPitch(double& pitch) {
  pitch = WrapPi(pitch);
  if (pitch > 0.5 * kPi) {
    pitch = kPi - pitch;
    return true;
  }
  if (pitch < -0.5 * kPi) {
    pitch = -kPi - pitch;
    return true;
  }
  return false;
}

}  // namespace

void CheckSensorParams(const SensorParams& p, std::vector<Violation>& out) { CheckBounds("sensors", p, out); }

// ---- Gaussian numbers -----------------------------------------------------------------------

double GaussianSource::NextSymmetricUniform() {
  // k has 53 random bits; (2k + 1 − 2^53) is an odd integer of magnitude < 2^53, so the quotient
  // is exact, symmetric about 0 and never 0 or ±1.
  constexpr double kTwo53 = 9007199254740992.0;
  const auto k = static_cast<double>(engine_() >> 11);
  return (2.0 * k + 1.0 - kTwo53) / kTwo53;
}

double GaussianSource::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia polar method: a point uniform in the unit disc (rejection), radius mapped to a
  // chi-square with 2 degrees of freedom.
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = NextSymmetricUniform();
    v = NextSymmetricUniform();
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

// ---- sensor model ---------------------------------------------------------------------------

SensorModel::SensorModel(const SensorParams& p)
    : p_(p),
      rate_noise_(DegToRad(p.rate_noise_deg_s)),
      rate_bias_(DegToRad(p.rate_bias_deg_s.x()), DegToRad(p.rate_bias_deg_s.y()), DegToRad(p.rate_bias_deg_s.z())),
      gauss_(static_cast<std::uint64_t>(p.seed)) {
  attitude_ = p.heading_noise != 0.0 || p.pitch_noise != 0.0 || p.roll_noise != 0.0 || p.heading_bias != 0.0 ||
              p.pitch_bias != 0.0 || p.roll_bias != 0.0;
  rates_ = p.rate_noise_deg_s != 0.0 || p.rate_bias_deg_s != Vec3::Zero();
  encoders_ = p.encoder_noise != 0.0 || p.encoder_resolution != 0.0;
  position_ = p.position_noise_m != 0.0;
  velocity_ = p.velocity_noise_mps != 0.0;
  active_ = attitude_ || rates_ || encoders_ || position_ || velocity_;
}

void SensorModel::Apply(SensorData& d) {
  if (!active_) return;
  if (attitude_) {
    const bool heading = p_.heading_noise != 0.0 || p_.heading_bias != 0.0;
    const bool pitch = p_.pitch_noise != 0.0 || p_.pitch_bias != 0.0;
    const bool roll = p_.roll_noise != 0.0 || p_.roll_bias != 0.0;
    double h = d.heading, th = d.pitch, r = d.roll;
    if (heading) {
      h += p_.heading_bias;
      if (p_.heading_noise != 0.0) h += p_.heading_noise * gauss_.Next();
    }
    if (pitch) {
      th += p_.pitch_bias;
      if (p_.pitch_noise != 0.0) th += p_.pitch_noise * gauss_.Next();
    }
    if (roll) {
      r += p_.roll_bias;
      if (p_.roll_noise != 0.0) r += p_.roll_noise * gauss_.Next();
    }
    bool turned = false;
    if (pitch) turned = FoldPitch(th);
    if (turned) {
      h += kPi;
      r += kPi;
    }
    d.heading = heading || turned ? WrapPi(h) : h;
    d.pitch = th;
    d.roll = roll || turned ? WrapPi(r) : r;
  }
  if (rates_) {
    for (int k = 0; k < 3; ++k) {
      d.w_b[k] += rate_bias_[k];
      if (rate_noise_ != 0.0) d.w_b[k] += rate_noise_ * gauss_.Next();
    }
  }
  if (encoders_) {
    for (int k = 0; k < 3; ++k) {
      if (p_.encoder_noise != 0.0) d.theta[k] += p_.encoder_noise * gauss_.Next();
      if (p_.encoder_resolution != 0.0) d.theta[k] = p_.encoder_resolution * std::round(d.theta[k] / p_.encoder_resolution);
    }
  }
  if (position_) {
    for (int k = 0; k < 3; ++k) d.p_0G[k] += p_.position_noise_m * gauss_.Next();
  }
  if (velocity_) {
    for (int k = 0; k < 3; ++k) d.v_b[k] += p_.velocity_noise_mps * gauss_.Next();
  }
}

}  // namespace swan

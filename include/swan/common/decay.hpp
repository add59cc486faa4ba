#pragma once
/// exp(−dt/τ) for the discrete first-order filters of loops that run at a fixed rate but take dt
/// from their time stamps, so that dt differs from one tick to the next only by rounding.
#include <cmath>
#include <limits>

namespace swan {

/// Caches exp(−dt/τ). A dt within 1e-9 relative of the cached one is answered to first order,
/// e^(−dt/τ) = e^(−dt₀/τ) (1 − (dt − dt₀)/τ), whose error ½((dt − dt₀)/τ)² is far below one
/// rounding for any filter the loops use; any other dt or τ is computed with std::exp.
class DecayFactor {
 public:
  double operator()(double dt, double tau) {
    const double d = dt - dt_;
    if (tau == tau_ && std::abs(d) <= 1e-9 * dt_) return value_ * (1.0 - d / tau);
    dt_ = dt;
    tau_ = tau;
    value_ = std::exp(-dt / tau);
    return value_;
  }

 private:
  double dt_{std::numeric_limits<double>::quiet_NaN()};
  double tau_{std::numeric_limits<double>::quiet_NaN()};
  double value_{0.0};
};

}  // namespace swan

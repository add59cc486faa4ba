#pragma once
// Drive integrator kernels shared by the step (plant_step.cpp) and by PlantModel::Build, which
// turns them into the piece maps of the event location (plant_model.cpp). Internal, not installed.
#include "swan/plant/plant_params.hpp"

namespace swan::internal {

struct DriveIncrement {
  double current, speed, angle;  ///< i⁺ [A], ω⁺ [rad/s], Δθ_m [rad]
};

/// One explicit step of length tau of L i' = u − R i − K_ω ω, J ω' = K_m i − b ω − d with constant
/// (u, d): rk4, or semi-implicit Euler (current first, then speed with the new current). The exact
/// integrator does not come here: it uses the matrices of its zero-order-hold discretisation.
inline DriveIncrement ExplicitDriveStep(const DriveParams& p, MotorIntegrator integrator, double tau,
                                        double i, double w, double u, double d) {
  if (integrator == MotorIntegrator::kSemiImplicitEuler) {
    const double i1 = i + tau * (u - p.resistance * i - p.k_omega * w) / p.inductance;
    const double w1 = w + tau * (p.k_m * i1 - p.viscous_friction * w - d) / p.rotor_inertia;
    return {i1, w1, tau * w1};
  }
  struct Rate {
    double di, dw;
  };
  auto ode = [&](double ii, double ww) {
    return Rate{(u - p.resistance * ii - p.k_omega * ww) / p.inductance,
                (p.k_m * ii - p.viscous_friction * ww - d) / p.rotor_inertia};
  };
  const Rate k1 = ode(i, w);
  const Rate k2 = ode(i + 0.5 * tau * k1.di, w + 0.5 * tau * k1.dw);
  const Rate k3 = ode(i + 0.5 * tau * k2.di, w + 0.5 * tau * k2.dw);
  const Rate k4 = ode(i + tau * k3.di, w + tau * k3.dw);
  const double w2 = w + 0.5 * tau * k1.dw, w3 = w + 0.5 * tau * k2.dw, w4 = w + tau * k3.dw;
  return {i + (tau / 6.0) * (k1.di + 2.0 * k2.di + 2.0 * k3.di + k4.di),
          w + (tau / 6.0) * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw),
          (tau / 6.0) * (w + 2.0 * w2 + 2.0 * w3 + w4)};
}

/// The electrical part alone while the shaft is stuck (ω ≡ 0), one explicit step of length tau.
inline double ExplicitStuckCurrent(const DriveParams& p, MotorIntegrator integrator, double tau, double i,
                                   double u) {
  if (integrator == MotorIntegrator::kSemiImplicitEuler) {
    return i + tau * (u - p.resistance * i) / p.inductance;
  }
  const double a = -p.resistance / p.inductance, b = u / p.inductance;
  const double ha = tau * a;  // RK4 of the scalar linear ODE i' = a i + b
  const double g = 1.0 + ha + ha * ha / 2.0 + ha * ha * ha / 6.0 + ha * ha * ha * ha / 24.0;
  return g * i + (g - 1.0) / a * b;
}

}  // namespace swan::internal

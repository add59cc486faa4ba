#include "swan/control/reference_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "swan/common/angles.hpp"

namespace swan {

void ReferenceModel::Discretise(double dt) {
  // exp(dt [A b; 0 0]) = [Φ Γ; 0 1] with A = [0 1; −ω² −2ζω], b = (0, ω²).
  const double w = p_.omega_n;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -w * w;
  m(1, 1) = -2.0 * p_.zeta * w;
  m(1, 2) = w * w;
  const Eigen::Matrix3d e = (m * dt).exp();
  phi_ = e.topLeftCorner<2, 2>();
  gamma_ = e.topRightCorner<2, 1>();
  dt_ = dt;
}

void ReferenceModel::Follow(double value, double rate) {
  x_ = {angle_ ? WrapPi(value) : value, rate};
  initialised_ = true;
}

double ReferenceModel::Step(double r, double dt) {
  if (!initialised_) Follow(r, 0.0);
  if (!(dt > 0.0)) return x_[0];
  if (dt != dt_) Discretise(dt);
  // For a heading the model heads for the equivalent of r nearest to its own state.
  const double target = angle_ ? x_[0] + WrapPi(r - x_[0]) : r;
  x_ = phi_ * x_ + gamma_ * target;
  if (angle_) x_[0] = WrapPi(x_[0]);
  return x_[0];
}

}  // namespace swan

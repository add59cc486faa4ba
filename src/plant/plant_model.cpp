// PlantModel::Build: bounds and consistency checks, mass matrix, drive discretisation.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "swan/common/bounds_check.hpp"
#include "swan/common/error.hpp"
#include "swan/plant/plant.hpp"
#include "drive_internal.hpp"

namespace swan {
namespace {

/// environment.current_profile: heights strictly increasing, currents as bounded as `current`.
/// Non-finite entries are left to the BoundsChecker (one message each).
void CheckCurrentProfile(const std::vector<Vec4>& rows, std::vector<Violation>& out) {
  constexpr double kMaxCurrent = 10.0;  // [m/s], the bound of environment.current
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row = "environment.current_profile[" + std::to_string(i) + "]";
    if (i > 0 && std::isfinite(rows[i][0]) && std::isfinite(rows[i - 1][0]) && !(rows[i][0] > rows[i - 1][0])) {
      out.push_back({row + "[0]", FormatNumber(rows[i][0]),
                     "must be > the height of the row before (" + FormatNumber(rows[i - 1][0]) +
                         " m): rows must be strictly increasing in y"});
    }
    for (int k = 1; k < 4; ++k) {
      if (std::isfinite(rows[i][k]) && !(std::abs(rows[i][k]) <= kMaxCurrent)) {
        out.push_back({row + "[" + std::to_string(k) + "]", FormatNumber(rows[i][k]),
                       "must be in [-10, 10] m/s"});
      }
    }
  }
}


/// exp(M) for a small matrix by scaling and squaring with a Taylor series (Build time only).
template <int N>
Eigen::Matrix<double, N, N> ExpMatrix(const Eigen::Matrix<double, N, N>& M) {
  using MatN = Eigen::Matrix<double, N, N>;
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.25) {
    scale *= 0.5;
    ++squarings;
  }
  const MatN A = M * scale;
  MatN term = MatN::Identity(), sum = MatN::Identity();
  for (int k = 1; k <= 20; ++k) {
    term = term * A / static_cast<double>(k);
    sum += term;
  }
  for (int k = 0; k < squarings; ++k) sum = sum * sum;
  return sum;
}

}  // namespace

PlantModel PlantModel::Build(const HullParams& hull, const PropellerParams& propeller,
                             const DuctParams& duct, const DriveParams& drives,
                             const EnvironmentParams& environment, const PlantNumerics& numerics,
                             const WristModel& wrist) {
  std::vector<Violation> v;
  CheckBounds("vehicle", hull, v);
  CheckBounds("propeller", propeller, v);
  CheckBounds("duct", duct, v);
  CheckBounds("drives", drives, v);
  CheckBounds("environment", environment, v);
  CheckBounds("simulation", numerics, v);

  CheckCurrentProfile(environment.current_profile, v);

  if (propeller.spin_direction != 1 && propeller.spin_direction != -1) {
    v.push_back({"propeller.spin_direction", std::to_string(propeller.spin_direction), "must be +1 or -1"});
  }

  PlantModel m;
  m.hull_ = hull;
  m.propeller_ = propeller;
  m.duct_ = duct;
  m.drives_ = drives;
  m.environment_ = environment;
  m.numerics_ = numerics;
  m.wrist_ = wrist;

  // Mass matrix M_RB + M_A (CG at the origin, principal axes), math.md §2.
  Vec6 diag;
  diag << Vec3::Constant(hull.mass) + hull.added_mass, hull.inertia + hull.added_inertia;
  m.mass_ = diag.asDiagonal();
  Eigen::LDLT<Mat6> ldlt(m.mass_);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(ldlt.vectorD().minCoeff() > 0.0) ||
      !diag.allFinite()) {
    v.push_back({"vehicle.added_mass", "", "the mass matrix M_RB + M_A must be positive definite"});
  } else {
    m.mass_inv_ = ldlt.solve(Mat6::Identity());
    m.mass_inv_diag_ = diag.cwiseInverse();
  }
  m.weight_ = hull.mass * environment.gravity;
  m.buoyancy_ = hull.buoyancy_ratio * m.weight_;

  // Hull step: keep the fastest restoring mode well resolved (RK4 accuracy).
  const double roll_inertia = hull.inertia.x() + hull.added_inertia.x();
  const double pitch_inertia = std::min(hull.inertia.y() + hull.added_inertia.y(), hull.inertia.z() + hull.added_inertia.z());
  const double w_restore = std::sqrt(std::abs(m.buoyancy_ * hull.metacentric_height) / std::max(1e-12, std::min(roll_inertia, pitch_inertia)));
  if (numerics.dt * w_restore > 0.2) {
    v.push_back({"simulation.dt", FormatNumber(numerics.dt), "must be <= 0.2 / omega_restoring = " + FormatNumber(0.2 / w_restore) + " s"});
  }

  // Drive sub-step.
  const int substeps = std::max(1, numerics.motor_substeps);
  const double h = numerics.dt / substeps;
  m.motor_step_ = h;
  const double tau_e = drives.inductance / drives.resistance;
  if (numerics.motor_integrator == MotorIntegrator::kExact) {
    // Exact for the linear part; friction and load are held over h, so keep h below L/(2R).
    if (h > 0.5 * tau_e) {
      v.push_back({"simulation.motor_substeps", std::to_string(numerics.motor_substeps),
                   "motor sub-step dt/motor_substeps = " + FormatNumber(h) + " s must be <= L/(2R) = " + FormatNumber(0.5 * tau_e) + " s with the exact motor integrator"});
    }
  } else if (h > tau_e / 20.0) {
    v.push_back({"simulation.motor_substeps", std::to_string(numerics.motor_substeps),
                 "motor sub-step dt/motor_substeps = " + FormatNumber(h) + " s must be <= L/(20 R) = " + FormatNumber(tau_e / 20.0) + " s with an explicit motor integrator"});
  }
  const double j_m = drives.rotor_inertia;
  m.static_friction_ = drives.coulomb_friction * drives.static_friction_ratio;
  // Stops and break-aways are located inside the sub-step, so no band is needed to catch them; a
  // user's band adds the classic Karnopp rest test |ω| < D_v on top (docs/plant.md "Friction").
  m.stick_band_ = drives.stick_band;

  // Exact ZOH discretisation of (i, ω, θ_m) with inputs (u, d), math.md §5, and the maps over
  // h / 2^j that locate the stick–slip switches (piece[0] is the whole sub-step).
  Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();
  aug(0, 0) = -drives.resistance / drives.inductance;
  aug(0, 1) = -drives.k_omega / drives.inductance;
  aug(1, 0) = drives.k_m / j_m;
  aug(1, 1) = -drives.viscous_friction / j_m;
  aug(2, 1) = 1.0;
  aug(0, 3) = 1.0 / drives.inductance;
  aug(1, 4) = -1.0 / j_m;
  if (aug.allFinite()) {
    const Eigen::Matrix<double, 5, 5> e = ExpMatrix<5>(aug * h);
    m.drive_zoh_.phi = e.topLeftCorner<3, 3>();
    m.drive_zoh_.gamma = e.topRightCorner<3, 2>();
    m.drive_zoh_.stuck_a = std::exp(-h / tau_e);
    m.drive_zoh_.stuck_b = (1.0 - m.drive_zoh_.stuck_a) / drives.resistance;
    for (int j = 0; j <= kDriveEventLevels; ++j) {
      const double tau = std::ldexp(h, -j);
      DrivePiece& piece = m.drive_zoh_.piece[static_cast<std::size_t>(j)];
      if (numerics.motor_integrator == MotorIntegrator::kExact) {
        const Eigen::Matrix<double, 5, 5> ej = j == 0 ? e : ExpMatrix<5>(aug * tau);
        piece.map << ej.block<3, 2>(0, 0), ej.block<3, 2>(0, 3);
        piece.stuck_a = std::exp(-tau / tau_e);
        piece.stuck_b = (1.0 - piece.stuck_a) / drives.resistance;
      } else {
        // The explicit integrators are affine in (i, ω, u, d) too: their map, column by column.
        const double unit[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
        for (int c = 0; c < 4; ++c) {
          const internal::DriveIncrement x = internal::ExplicitDriveStep(
              drives, numerics.motor_integrator, tau, unit[c][0], unit[c][1], unit[c][2], unit[c][3]);
          piece.map.col(c) << x.current, x.speed, x.angle;
        }
        piece.stuck_a = internal::ExplicitStuckCurrent(drives, numerics.motor_integrator, tau, 1.0, 0.0);
        piece.stuck_b = internal::ExplicitStuckCurrent(drives, numerics.motor_integrator, tau, 0.0, 1.0);
      }
    }
  }

  // Explicit inertial coupling of the platform: the reflected platform inertia must stay small
  // against the drive's own inertia at the joint, J_m i_g² η_g (else the lagged θ̈ is unstable).
  {
    const Mat3 J_home = CalcJacobian(wrist, wrist.theta_home(), Mat3::Identity());
    const Eigen::JacobiSVD<Mat3> svd(J_home);
    const double s_min = svd.singularValues().minCoeff();
    const double reflected = std::max(duct.inertia_axial, duct.inertia_transverse) / std::max(1e-12, s_min * s_min);
    const double own = j_m * drives.gear_ratio * drives.gear_ratio * drives.gear_efficiency;
    if (!(reflected <= 0.5 * own)) {
      v.push_back({"duct.inertia_axial", FormatNumber(duct.inertia_axial),
                   "reflected platform inertia " + FormatNumber(reflected) + " kg*m^2 must be <= half the drive inertia at the joint J i_g^2 eta_g = " + FormatNumber(own) + " kg*m^2"});
    }
  }

  const double rho = environment.water_density, d = propeller.diameter;
  m.thrust_gain_ = rho * std::pow(d, 4) * propeller.k_t;
  m.torque_gain_ = rho * std::pow(d, 5) * propeller.k_q;
  m.prop_decay_ = propeller.time_constant > 0.0 ? std::exp(-numerics.dt / propeller.time_constant) : 0.0;
  m.current_decay_ = std::exp(-numerics.dt / environment.current_time_constant);
  m.current_gain_ = std::sqrt(std::max(0.0, 1.0 - m.current_decay_ * m.current_decay_));
  m.current_varies_ = environment.current_sigma.maxCoeff() > 0.0;

  if (!v.empty()) throw ConfigError("", std::move(v));
  return m;
}

}  // namespace swan

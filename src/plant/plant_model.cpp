// PlantModel::Build: bounds and consistency checks, mass matrix, drive discretisation, the
// constants the step uses.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swan/common/bounds_check.hpp"
#include "swan/common/error.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

/// environment.current_profile: heights strictly increasing, currents within the bounds of
/// environment.current. Non-finite entries are left to the BoundsChecker (one message each).
void CheckCurrentProfile(EnvironmentParams environment, std::vector<Violation>& out) {
  DeclaredBounds current("current");
  environment.Visit(current);
  const std::vector<Vec4>& rows = environment.current_profile;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row = "environment.current_profile[" + std::to_string(i) + "]";
    if (i > 0 && std::isfinite(rows[i][0]) && std::isfinite(rows[i - 1][0]) && !(rows[i][0] > rows[i - 1][0])) {
      out.push_back({row + "[0]", FormatNumber(rows[i][0]),
                     "must be > the height of the row before (" + FormatNumber(rows[i - 1][0]) +
                         " m): rows must be strictly increasing in y"});
    }
    for (int k = 1; k < 4; ++k) {
      if (std::isfinite(rows[i][k]) && !current.bounds().Contains(rows[i][k])) {
        out.push_back({row + "[" + std::to_string(k) + "]", FormatNumber(rows[i][k]),
                       "must be " + BoundsText(current.bounds(), "m/s")});
      }
    }
  }
}

/// The hull step must resolve the fastest restoring mode (RK4 accuracy): dt ω_restoring ≤ 0.2.
void CheckHullStep(const HullParams& hull, double buoyancy, double dt, std::vector<Violation>& out) {
  const double roll_inertia = hull.inertia.x() + hull.added_inertia.x();
  const double pitch_inertia =
      std::min(hull.inertia.y() + hull.added_inertia.y(), hull.inertia.z() + hull.added_inertia.z());
  const double w_restore =
      std::sqrt(std::abs(buoyancy * hull.metacentric_height) / std::max(1e-12, std::min(roll_inertia, pitch_inertia)));
  if (dt * w_restore > 0.2) {
    out.push_back({"simulation.dt", FormatNumber(dt),
                   "must be <= 0.2 / omega_restoring = " + FormatNumber(0.2 / w_restore) + " s"});
  }
}

/// Explicit inertial coupling of the platform: the reflected platform inertia must stay small
/// against the drive's own inertia at the joint, J_m i_g² η_g (else the lagged θ̈ is unstable).
void CheckPlatformCoupling(const DuctParams& duct, const DriveParams& drives, const WristModel& wrist,
                           std::vector<Violation>& out) {
  const Mat3 J_home = CalcJacobian(wrist, wrist.theta_home(), Mat3::Identity());
  const Vec3 singular_values = J_home.jacobiSvd().singularValues();
  const double s_min = singular_values.minCoeff();
  const double reflected = std::max(duct.inertia_axial, duct.inertia_transverse) / std::max(1e-12, s_min * s_min);
  const double own = drives.rotor_inertia * drives.gear_ratio * drives.gear_ratio * drives.gear_efficiency;
  if (!(reflected <= 0.5 * own)) {
    out.push_back({"duct.inertia_axial", FormatNumber(duct.inertia_axial),
                   "reflected platform inertia " + FormatNumber(reflected) +
                       " kg*m^2 must be <= half the drive inertia at the joint J i_g^2 eta_g = " + FormatNumber(own) +
                       " kg*m^2"});
  }
}

}  // namespace

PlantModel PlantModel::Build(const HullParams& hull, const PropellerParams& propeller, const DuctParams& duct,
                             const DriveParams& drives, const EnvironmentParams& environment,
                             const PlantNumerics& numerics, const WristModel& wrist, std::vector<Violation>& problems) {
  std::vector<Violation>& v = problems;
  CheckBounds("vehicle", hull, v);
  CheckBounds("propeller", propeller, v);
  CheckBounds("duct", duct, v);
  CheckBounds("drives", drives, v);
  CheckBounds("environment", environment, v);
  CheckBounds("simulation", numerics, v);
  CheckCurrentProfile(environment, v);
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
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(ldlt.vectorD().minCoeff() > 0.0) || !diag.allFinite()) {
    v.push_back({"vehicle.added_mass", "", "the mass matrix M_RB + M_A must be positive definite"});
  } else {
    m.mass_inv_ = ldlt.solve(Mat6::Identity());
    m.mass_inv_diag_ = diag.cwiseInverse();
  }
  m.weight_ = hull.mass * environment.gravity;
  m.buoyancy_ = hull.buoyancy_ratio * m.weight_;
  CheckHullStep(hull, m.buoyancy_, numerics.dt, v);

  // Drives (drive.cpp). Stops and break-aways are located inside the sub-step, so no band is
  // needed to catch them; a user's band adds the classic Karnopp rest test |ω| < D_v on top
  // (docs/plant.md "Friction").
  m.motor_step_ = numerics.dt / std::max(1, numerics.motor_substeps);
  CheckDriveStep(drives, numerics, v);
  m.static_friction_ = drives.coulomb_friction * drives.static_friction_ratio;
  m.stick_band_ = drives.stick_band;
  m.drive_zoh_ = MakeDriveDiscretisation(drives, numerics.motor_integrator, m.motor_step_);
  CheckPlatformCoupling(duct, drives, wrist, v);

  const double rho = environment.water_density, d = propeller.diameter;
  m.thrust_gain_ = rho * std::pow(d, 4) * propeller.k_t;
  m.torque_gain_ = rho * std::pow(d, 5) * propeller.k_q;
  m.prop_decay_ = propeller.time_constant > 0.0 ? std::exp(-numerics.dt / propeller.time_constant) : 0.0;
  m.current_decay_ = std::exp(-numerics.dt / environment.current_time_constant);
  m.current_gain_ = std::sqrt(std::max(0.0, 1.0 - m.current_decay_ * m.current_decay_));
  m.current_varies_ = environment.current_sigma.maxCoeff() > 0.0;
  return m;
}

PlantModel PlantModel::Build(const HullParams& hull, const PropellerParams& propeller, const DuctParams& duct,
                             const DriveParams& drives, const EnvironmentParams& environment,
                             const PlantNumerics& numerics, const WristModel& wrist) {
  std::vector<Violation> problems;
  PlantModel m = Build(hull, propeller, duct, drives, environment, numerics, wrist, problems);
  if (!problems.empty()) throw ConfigError("", std::move(problems));
  return m;
}

}  // namespace swan

#pragma once
/// The three wrist DC drives: state, the discretisation PlantModel::Build prepares, and one drive
/// sub-step with dry friction (math.md §5; docs/plant.md "Wrist drives and their coupling").
/// Everything about the drive model is defined in src/plant/drive.cpp.
#include <array>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/types.hpp"
#include "swan/plant/plant_params.hpp"

namespace swan {

class PlantModel;

/// Stick–slip switches inside a drive sub-step are located to h / 2^kDriveEventLevels.
inline constexpr int kDriveEventLevels = 20;

/// One drive's continuous state.
struct MotorState {
  double current{0.0};  ///< armature current i [A]
  double speed{0.0};    ///< shaft speed ω_m [rad/s]
  bool stuck{true};     ///< Karnopp stick phase (speed exactly 0)
};

/// One drive's linear map over a piece of the sub-step, of length h / 2^j, with the motor
/// integrator in use: (i, ω_m, Δθ_m)⁺ = map · (i, ω_m, u, d)ᵀ while slipping, and
/// i⁺ = stuck_a i + stuck_b u while stuck (ω_m ≡ 0).
struct DrivePiece {
  Eigen::Matrix<double, 3, 4> map{Eigen::Matrix<double, 3, 4>::Zero()};
  double stuck_a{1.0};
  double stuck_b{0.0};
};

/// Exact zero-order-hold discretisation of one drive's linear part over the motor sub-step h.
/// State x = (i, ω_m, θ_m), inputs (u, d) with d = friction + load torque at the shaft:
///   x⁺ = Φ x + Γ (u, d)ᵀ.  While stuck (ω_m ≡ 0): i⁺ = stuck_a i + stuck_b u.
/// `piece[j]` is the map over h / 2^j of whichever integrator is in use (piece[0] = the full
/// sub-step); the sub-steps with a stop, a reversal or a break-away are composed from them.
struct DriveDiscretisation {
  Eigen::Matrix3d phi{Eigen::Matrix3d::Identity()};
  Eigen::Matrix<double, 3, 2> gamma{Eigen::Matrix<double, 3, 2>::Zero()};
  double stuck_a{1.0};
  double stuck_b{0.0};
  std::array<DrivePiece, kDriveEventLevels + 1> piece{};
};

/// The discretisation of the drives over the sub-step h with `integrator` (left at its defaults
/// when the parameters are not finite; PlantModel::Build reports those).
DriveDiscretisation MakeDriveDiscretisation(const DriveParams& p, MotorIntegrator integrator, double h);

/// Appends a violation when the motor sub-step dt / motor_substeps is too long for the
/// integrator: above L/(2R) for the exact one, above L/(20 R) for an explicit one.
void CheckDriveStep(const DriveParams& p, const PlantNumerics& numerics, std::vector<Violation>& out);

/// One drive sub-step of length m.motor_step() with voltage u (already saturated) and load torque
/// at the shaft; dry friction with stiction (docs/plant.md "Friction"): a stop, a reversal or a
/// break-away inside the sub-step is located to h / 2^kDriveEventLevels and the sub-step goes on
/// in the new phase. Returns the shaft angle increment [rad]; writes the friction torque of the
/// phase the sub-step ends in (while stuck: the torque the friction holds).
double StepDrive(const PlantModel& m, double u, double load_shaft, MotorState& s, double* friction_out = nullptr);

}  // namespace swan

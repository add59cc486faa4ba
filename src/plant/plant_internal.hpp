#pragma once
// The named steps StepPlant is made of, each defined with its model part: drive.cpp, hull.cpp,
// current.cpp, propeller.cpp, wrist_loads.cpp. Internal, not installed; no allocation.
#include "swan/plant/plant.hpp"

namespace swan::plant_internal {

// ---- drives (drive.cpp) ------------------------------------------------------------------------

/// Index of the drive the injected fault acts on at time t, −1 when none does (docs/reliability.md).
int ActiveDriveFault(const DriveParams& p, double t);

/// The commanded voltages saturated at ±U_max, with a run-away amplifier at +U_max and a drive
/// whose power is cut at 0 (winding shorted).
Vec3 DriveVoltages(const DriveParams& p, const ActuatorCommand& cmd, int fault);

/// What one drive did over one motor sub-step of the plant.
struct DriveSubStep {
  double voltage{0.0};      ///< applied after the current fold-back [V]
  double friction{0.0};     ///< friction torque at the shaft [N·m]
  double shaft_angle{0.0};  ///< shaft angle increment Δθ_m [rad]
};
/// One drive over one motor sub-step with voltage u and load torque at the shaft: current
/// fold-back at the current limit, the injected fault when `faulty` (a seized shaft, or a weakened
/// motor), dry friction (StepDrive), the current clamped to the limit.
DriveSubStep StepPlantDrive(const PlantModel& m, double u, double load_shaft, bool faulty, MotorState& ms);

// ---- water current (current.cpp) ---------------------------------------------------------------

/// The random numbers of the current variation, seeded from environment.seed.
GaussianStream SeedGaussianStream(int seed);
/// Water velocity in {0} over a step from s: mean, variation, depth profile at the height of G.
Vec3 WaterCurrent(const PlantModel& m, const PlantState& s);
/// One step of the Gauss–Markov variation (nothing when every current_sigma is 0).
void StepCurrentVariation(const PlantModel& m, Vec3& variation, GaussianStream& g);

// ---- propeller (propeller.cpp) -----------------------------------------------------------------

/// One step of the propeller speed n towards `command`: lag, then rate limit.
void StepPropellerSpeed(const PlantModel& m, double command, double& n);
/// Thrust and torque averaged over the step's start and end speeds at axial water speed V_a.
PropellerForces MeanPropellerForces(const PlantModel& m, double n_start, double n_end, double axial_speed);

// ---- wrist reaction (wrist_loads.cpp) ----------------------------------------------------------

/// The moving frame at one end of a step: its Jacobian inverse, thrust axis and joint rates.
struct WristPoseAt {
  Mat3 J_inv{Mat3::Zero()};
  Vec3 t_s{0.0, 0.0, 1.0};
  Vec3 theta_rate{Vec3::Zero()};
};
/// Mean moment the legs deliver to the moving frame over a step, in {s}: the change of its angular
/// momentum from `start` to `end` over dt, less the mean water torque on the duct about t.
Vec3 MeanWristReaction(const PlantModel& m, const WristPoseAt& start, const WristPoseAt& end, double duct_torque_mean);

// ---- hull (hull.cpp) ---------------------------------------------------------------------------

/// One hull step of numerics.dt under the wrench tau = (force, moment about G) in {b}, held over
/// the step, in the water current current_0 (world axes), with numerics.hull_integrator.
void StepHull(const PlantModel& m, const Vec6& tau, const Vec3& current_0, PlantState& s);

}  // namespace swan::plant_internal

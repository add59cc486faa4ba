#pragma once
/// The speed loop and the roll/duct loop of a scenario as margin reports (docs/analysis.md §8.1,
/// math.md §12.7). Both are linearised about the level trim at each requested speed:
///   speed: broken at the thrust command T*; n* = sqrt(T*/(ρD⁴K_T)) linearised at the trim thrust,
///     the vehicle (propeller lag, surge and its couplings) from n* to the surge speed u, and
///     SpeedController's sampled PI on u;
///   roll: broken at the demanded roll moment M*; the torque balance's σ̇*(M*) linearised at the
///     balancing duct rate of the trim propeller speed, the duct drive (a first-order lag on the
///     joint reference σ − ϑ, the duct drag 2 K_d |σ̇0| and inertia I_a), the vehicle from the roll
///     torque to (ϑ, p), and TorqueBalance's sampled PID on (ϑ, p).
#include <string>
#include <vector>

#include "swan/analysis/loop_report.hpp"
#include "swan/analysis/vehicle_linear.hpp"
#include "swan/control/speed.hpp"
#include "swan/control/tvc_params.hpp"

namespace swan {

struct ScenarioModel;

/// dn*/dT* of n* = sgn(T) sqrt(|T|/(ρD⁴K_T)) at thrust T > 0: 1/(2 sqrt(ρD⁴K_T T)) [rev/s per N].
double PropSpeedSlope(const VehicleModelParams& m, double thrust);

/// Continuous surge plant from the thrust command T* [N] to the surge speed u [m/s]: the gain
/// dn*/dT* at `thrust`, then the vehicle model (input n*, output u; the other inputs held).
StateSpace SpeedPlant(const LinearModel& vehicle, const VehicleModelParams& m, double thrust);

/// SpeedController::Update's PI on the measured speed u, sampled at dt, with the sign that closes
/// the loop as u = r − y: y_k = K_p u_k + K_i (I_k + u_k dt), I_{k+1} = I_k + u_k dt (the integral
/// is updated before it is used). dt = 0: the continuous PI K_p + K_i/s.
StateSpace SpeedPi(const SpeedParams& p, double dt);

/// The speed loop broken at T*: the PI after the plant held by a ZOH at dt (dt = 0: continuous),
/// with an optional one-sample delay on T*.
StateSpace SpeedOpenLoop(const LinearModel& vehicle, const SpeedParams& gains, const VehicleModelParams& m,
                         double thrust, double dt, bool one_sample_delay);

/// The linearised duct path of the roll loop at one operating point.
struct DuctPath {
  double command_gain{0.0};  ///< dσ̇*/dM* = −1/(cos ε · 2 K̂_d |σ̇0|) [rad/s per N·m]
  double drag_slope{0.0};    ///< 2 K_d |σ̇0|: −dQ_d/dσ̇ of the plant's duct [N·m·s/rad]
  double inertia{0.0};       ///< I_a, duct + platform about the thrust axis [kg·m²]
  double lag{0.0};           ///< first-order lag of the drives following the joint reference [s]
  double duct_rate{0.0};     ///< |σ̇0|, the rate that balances the propeller torque [rad/s]
};

/// The duct path at propeller speed n [rev/s] and tilt ε [rad]: |σ̇0| = sqrt(ρD⁵K_Q/K_d)|n| of the
/// plant (the roll integral makes the controller's command reach it), K̂_d the controller's.
DuctPath RollDuctPath(const PlantModel& plant, const ControllerModelParams& model, double prop_speed, double tilt,
                      double lag);

/// Continuous roll plant from M* [N·m] to (ϑ [rad], p [rad/s]): state s = σ̇ − σ̇0 of the duct
/// relative to the hull, lag·ṡ = command_gain·M* − ϑ̇ − s (the allocation's joint reference is
/// σ − ϑ), torque along t_b −(drag_slope·s + inertia·ṡ) into the vehicle model. lag > 0.
StateSpace RollPlant(const LinearModel& vehicle, const DuctPath& duct);

/// TorqueBalance::Update's roll PID on (ϑ, p) with the sign that closes the loop as u = r − y:
/// y_k = k_ϑ ϑ_k + k_p p_k + k_i I_k, I_{k+1} = I_k + ϑ_k dt (the integral is used before it is
/// updated). dt = 0: continuous (İ = ϑ).
StateSpace RollPid(const TorqueBalanceParams& p, double dt);

/// The roll loop broken at M*: the PID after the plant held by a ZOH at dt (dt = 0: continuous),
/// with an optional one-sample delay on M*.
StateSpace RollOpenLoop(const LinearModel& vehicle, const DuctPath& duct, const TorqueBalanceParams& gains, double dt,
                        bool one_sample_delay);

/// First-order lag standing for the drives following the duct's joint reference [s] (the same
/// servo lag as the attitude loops, docs/analysis.md §8.1).
inline constexpr double kDuctServoLag = 0.03;

struct SpeedRollReports {
  std::vector<LoopReport> loops;
  std::vector<std::string> refused;  ///< one line per speed without a level trim
};

/// speed_U<speed> and roll_U<speed> (and *_delay1) for each speed [m/s] through the water. The roll
/// loop is left out when the torque balance has no roll feedback (mode off or feedforward).
SpeedRollReports SpeedRollLoopReports(const ScenarioModel& model, const std::vector<double>& speeds);

}  // namespace swan

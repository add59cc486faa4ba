#pragma once
/// Linearisation of the hull + thrust-vector model (swan/analysis/trim.hpp) about a trim by central
/// differences, with a step-size study, and its modes named by their dominant states
/// (docs/linearization.md §3, §4).
#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "swan/analysis/lti.hpp"
#include "swan/analysis/trim.hpp"

namespace swan {

/// ẋ = A x + B u, y = C x + D u (dt = 0: continuous), with named states, inputs and outputs: the
/// analysis layer's one state-space type.
using LinearModel = StateSpace;

/// How much the central-difference Jacobians change when the step is halved.
struct StepStudy {
  std::vector<double> steps;  ///< relative step sizes h, h/2, h/4
  /// max |A_h − A_{h/2}| and max |A_{h/2} − A_{h/4}| over the entries (same for B), absolute.
  double change_A_half{0.0}, change_A_quarter{0.0}, change_B_half{0.0}, change_B_quarter{0.0};
  double max_abs_A{0.0}, max_abs_B{0.0};  ///< size of the entries, for scale
};

/// A and B by central differences at relative step h: the step of variable j is
/// h · max(1, |z_j|). C = I (the outputs are the states), D = 0. `current_0` is the uniform
/// current of VehicleDerivative (zero: still water).
LinearModel LinearizeVehicle(const PlantModel& m, const VehicleState& x0, const VehicleInput& u0, double h = 1e-6,
                             const Eigen::Vector3d& current_0 = Eigen::Vector3d::Zero());
/// The same at h, h/2, h/4; returns the model at h/4 and fills the study.
LinearModel LinearizeVehicleWithStudy(const PlantModel& m, const VehicleState& x0, const VehicleInput& u0,
                                      StepStudy& study, double h = 1e-6,
                                      const Eigen::Vector3d& current_0 = Eigen::Vector3d::Zero());

/// One speed of a loop family's schedule: the level trim (low branch) and the vehicle linearised
/// about it.
struct LevelPoint {
  double speed{0.0};  ///< U [m/s]
  TrimResult trim;
  LinearModel vehicle;
};
/// A LevelPoint for each speed with a level trim, in order; each speed without one is left out
/// and adds "no level trim at U m/s: reason" to `refused` (the loop reports and `swan tune` share it).
std::vector<LevelPoint> LevelPoints(const PlantModel& m, const std::vector<double>& speeds,
                                    std::vector<std::string>& refused);

struct Mode {
  std::complex<double> eigenvalue;  ///< [1/s]
  std::string name;                 ///< surge, heave/pitch, sway/yaw, roll, propeller
  std::string dominant_state;       ///< the state with the largest share of the eigenvector
  double share{0.0};                ///< the named group's share of the (scaled) eigenvector, 0..1
};
/// Eigenvalues of A, each named by the group of states holding most of its eigenvector (states
/// scaled by 1 m/s, 1 rad/s, 1 rad, 1 m, 10 rev/s); sorted by real part, then imaginary part.
std::vector<Mode> VehicleModes(const LinearModel& lin);

}  // namespace swan

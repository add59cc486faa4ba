// Central-difference linearisation of the hull + thrust-vector model and its modes
// (docs/linearization.md §3, §4).
#include "swan/analysis/vehicle_linear.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "swan/common/format.hpp"

namespace swan {
namespace {

template <class Vec>
double StepOf(const Vec& z, int j, double h) {
  return h * std::max(1.0, std::abs(z[j]));
}

std::vector<std::string> ToStrings(const auto& names) { return {names.begin(), names.end()}; }

// Group of each state for naming the modes.
constexpr std::array<const char*, kVehicleStates> kGroup{"surge",    "heave/pitch", "sway/yaw", "roll",
                                                         "sway/yaw", "heave/pitch", "roll",     "heave/pitch",
                                                         "sway/yaw", "heave/pitch", "propeller"};
constexpr std::array<const char*, 5> kGroups{"surge", "heave/pitch", "sway/yaw", "roll", "propeller"};

}  // namespace

LinearModel LinearizeVehicle(const PlantModel& m, const VehicleState& x0, const VehicleInput& u0, double h,
                             const Eigen::Vector3d& c) {
  LinearModel lin;
  lin.A.resize(kVehicleStates, kVehicleStates);
  lin.B.resize(kVehicleStates, kVehicleInputs);
  for (int j = 0; j < kVehicleStates; ++j) {
    const double s = StepOf(x0, j, h);
    VehicleState xp = x0, xm = x0;
    xp[j] += s;
    xm[j] -= s;
    lin.A.col(j) = (VehicleDerivative(m, xp, u0, c) - VehicleDerivative(m, xm, u0, c)) / (2.0 * s);
  }
  for (int j = 0; j < kVehicleInputs; ++j) {
    const double s = StepOf(u0, j, h);
    VehicleInput up = u0, um = u0;
    up[j] += s;
    um[j] -= s;
    lin.B.col(j) = (VehicleDerivative(m, x0, up, c) - VehicleDerivative(m, x0, um, c)) / (2.0 * s);
  }
  lin.C = Eigen::MatrixXd::Identity(kVehicleStates, kVehicleStates);
  lin.D = Eigen::MatrixXd::Zero(kVehicleStates, kVehicleInputs);
  lin.state_names = ToStrings(VehicleStateNames());
  lin.input_names = ToStrings(VehicleInputNames());
  lin.output_names = lin.state_names;
  return lin;
}

std::vector<LevelPoint> LevelPoints(const PlantModel& m, const std::vector<double>& speeds,
                                    std::vector<std::string>& refused) {
  std::vector<LevelPoint> out;
  for (const double speed : speeds) {
    TrimResult trim = FindTrim(m, {.speed = speed, .climb = 0.0, .branch = TrimBranch::kLow});
    if (!trim.ok) {
      refused.push_back(Printf("no level trim at %.6g m/s: %s", speed, trim.reason.c_str()));
      continue;
    }
    LinearModel vehicle = LinearizeVehicle(m, trim.x, trim.u);
    out.push_back({.speed = speed, .trim = std::move(trim), .vehicle = std::move(vehicle)});
  }
  return out;
}

LinearModel LinearizeVehicleWithStudy(const PlantModel& m, const VehicleState& x0, const VehicleInput& u0,
                                      StepStudy& study, double h, const Eigen::Vector3d& c) {
  const LinearModel l1 = LinearizeVehicle(m, x0, u0, h, c);
  const LinearModel l2 = LinearizeVehicle(m, x0, u0, 0.5 * h, c);
  LinearModel l4 = LinearizeVehicle(m, x0, u0, 0.25 * h, c);
  study.steps = {h, 0.5 * h, 0.25 * h};
  study.change_A_half = (l1.A - l2.A).cwiseAbs().maxCoeff();
  study.change_A_quarter = (l2.A - l4.A).cwiseAbs().maxCoeff();
  study.change_B_half = (l1.B - l2.B).cwiseAbs().maxCoeff();
  study.change_B_quarter = (l2.B - l4.B).cwiseAbs().maxCoeff();
  study.max_abs_A = l4.A.cwiseAbs().maxCoeff();
  study.max_abs_B = l4.B.cwiseAbs().maxCoeff();
  return l4;
}

std::vector<Mode> VehicleModes(const LinearModel& lin) {
  const Eigen::Index n = lin.A.rows();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  if (n == kVehicleStates) scale[kXProp] = 10.0;
  // Eigenvectors of the scaled matrix S⁻¹ A S, so that each state counts in its own unit.
  const Eigen::MatrixXd As = scale.cwiseInverse().asDiagonal() * lin.A * scale.asDiagonal();
  const Eigen::EigenSolver<Eigen::MatrixXd> es(As);
  std::vector<Mode> modes;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::VectorXd w = es.eigenvectors().col(k).cwiseAbs2();
    Mode mode;
    mode.eigenvalue = es.eigenvalues()[k];
    Eigen::Index best = 0;
    w.maxCoeff(&best);
    mode.dominant_state = best < static_cast<Eigen::Index>(lin.state_names.size()) ? lin.state_names[best] : "";
    double best_share = -1.0;
    for (const char* g : kGroups) {
      double sum = 0.0;
      for (Eigen::Index i = 0; i < n && i < kVehicleStates; ++i)
        if (std::string_view(kGroup[static_cast<std::size_t>(i)]) == g) sum += w[i];
      if (sum > best_share) {
        best_share = sum;
        mode.name = g;
      }
    }
    mode.share = best_share / w.sum();
    modes.push_back(mode);
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    if (a.eigenvalue.real() != b.eigenvalue.real()) return a.eigenvalue.real() < b.eigenvalue.real();
    return a.eigenvalue.imag() < b.eigenvalue.imag();
  });
  return modes;
}

}  // namespace swan

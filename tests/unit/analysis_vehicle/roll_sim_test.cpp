// The linear roll/duct loop (docs/analysis.md §8.1) against the nonlinear closed-loop simulation:
// the recovery from an initial roll at 1 m/s.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis_test_util.hpp"
#include "swan/analysis/speed_roll_loops.hpp"
#include "swan/common/angles.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {
namespace {

class RollSink final : public TelemetrySink {
 public:
  explicit RollSink(std::vector<double>& roll) : roll_(roll) {}
  void Write(const TelemetryRow& row) override { roll_.push_back(row[static_cast<int>(Col::kRoll)]); }

 private:
  std::vector<double>& roll_;
};

// Level flight at 1 m/s along X0 towards a far waypoint, the propeller at its trim speed, the
// hull rolled by roll_deg at t = 0; roll recorded at 100 Hz (the vehicle rate).
std::vector<double> RunRoll(double roll_deg, double prop_speed, int duration, double speed = 1.0,
                            const std::string& controller = "") {
  const std::string yaml =
      "name: roll_recovery\n"
      "initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0, roll_deg: " +
      std::to_string(roll_deg) + ", speed: " + std::to_string(speed) + ", prop_speed: " + std::to_string(prop_speed) +
      "}\n"
      "mission:\n"
      "  type: waypoints\n"
      "  waypoints: {points: [[2000, 0, 0]], speed: " +
      std::to_string(speed) + ", acceptance: 1}\n" + controller + "simulation: {duration: " + std::to_string(duration) +
      ", record_rate: 100}\n";
  const ScenarioModel model = LoadAndBuildScenarioText(yaml, "roll_recovery", {});
  std::vector<double> roll;
  RollSink sink(roll);
  const RunResult r = RunScenario(model, &sink);
  EXPECT_NE(r.status, RunStatus::kDiverged) << r.message;
  return roll;
}

// The sampled roll loop (N = 0, as simulated) closed, from ϑ = roll0 with everything else at trim.
std::vector<double> LinearRoll(double roll0, int samples, double& prop_speed) {
  const PlantModel plant = test::DefaultPlant();
  const TrimResult trim = FindTrim(plant, {.speed = 1.0, .climb = 0.0});
  prop_speed = trim.prop_speed;
  const LinearModel vehicle = LinearizeVehicle(plant, trim.x, trim.u);
  const DuctPath path =
      RollDuctPath(plant, ControllerModelParams{}, trim.prop_speed, std::abs(trim.u[kUDeltaD]), kDuctServoLag);
  const StateSpace open = RollOpenLoop(vehicle, path, TorqueBalanceParams{}, 0.01, false);
  const Eigen::MatrixXd a_cl = open.A - open.B * open.C / (1.0 + open.D(0, 0));
  // The plant's states come first in the open loop (Series keeps their order); ϑ is state kXRoll.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(open.states());
  x[kXRoll] = roll0;
  std::vector<double> roll;
  for (int k = 0; k < samples; ++k) {
    roll.push_back(x[kXRoll]);
    x = a_cl * x;
  }
  return roll;
}

TEST(RollSim, TheSimulatedRollRecoveryFollowsTheLinearRollLoop) {
  const double roll0 = DegToRad(5.0);
  double prop_speed = 0.0;
  const std::vector<double> lin = LinearRoll(roll0, 600, prop_speed);
  const std::vector<double> sim = RunRoll(5.0, prop_speed, 6);
  ASSERT_GE(sim.size(), lin.size());
  double worst = 0.0;
  std::size_t lin_min = 0, sim_min = 0;
  for (std::size_t k = 0; k < lin.size(); ++k) {
    worst = std::max(worst, std::abs(sim[k] - lin[k]));
    if (lin[k] < lin[lin_min]) lin_min = k;
    if (sim[k] < sim[sim_min]) sim_min = k;
  }
  std::printf("  roll undershoot: linear %.4g deg at %.2f s, simulated %.4g deg at %.2f s; worst gap %.4g deg\n",
              RadToDeg(lin[lin_min]), 0.01 * lin_min, RadToDeg(sim[sim_min]), 0.01 * sim_min, RadToDeg(worst));
  for (std::size_t k = 0; k < lin.size(); k += 50)
    std::printf("  t %.1f s: linear %.4f sim %.4f deg\n", 0.01 * k, RadToDeg(lin[k]), RadToDeg(sim[k]));
  EXPECT_LT(worst, 0.15 * roll0);
  EXPECT_NEAR(0.01 * sim_min, 0.01 * lin_min, 0.1);
}

// Real part of the open roll channel's pair: the complex eigenvalue of RollPlant with the
// largest share of its eigenvector in (p, ϑ, duct rate).
double RollPairGrowth(const PlantModel& plant, const TrimResult& trim) {
  const LinearModel vehicle = LinearizeVehicle(plant, trim.x, trim.u);
  const DuctPath path =
      RollDuctPath(plant, ControllerModelParams{}, trim.prop_speed, std::abs(trim.u[kUDeltaD]), kDuctServoLag);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(RollPlant(vehicle, path).A);
  double growth = 0.0, share = 0.0;
  for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k) {
    const Eigen::VectorXcd v = eig.eigenvectors().col(k);
    const double s = std::hypot(std::abs(v[kXp]), std::abs(v[kXRoll]), std::abs(v[kVehicleStates])) / v.norm();
    if (std::abs(eig.eigenvalues()[k].imag()) > 1e-6 && s > share) {
      share = s;
      growth = eig.eigenvalues()[k].real();
    }
  }
  return growth;
}

// Largest |roll| over [t0, t0 + 5 s) of a trace at 100 Hz.
double RollAmplitude(const std::vector<double>& roll, double t0) {
  double a = 0.0;
  for (std::size_t k = static_cast<std::size_t>(100 * t0); k < static_cast<std::size_t>(100 * (t0 + 5)); ++k)
    a = std::max(a, std::abs(roll.at(k)));
  return a;
}

TEST(RollSim, WithoutRollFeedbackTheRollFreeDuctUndampsTheRollAtTwoMetresASecond) {
  // Feed-forward only: the open roll channel of RollPlant. Its roll pair has Re s = −0.044 1/s at
  // 1 m/s and +0.031 1/s at 2 m/s (SpeedRollMargins.HoldingTheDuct...): the simulated roll
  // oscillation from a 2° start must decay at 1 m/s and grow at 2 m/s.
  const PlantModel plant = test::DefaultPlant();
  for (const double speed : {1.0, 2.0}) {
    const TrimResult trim = FindTrim(plant, {.speed = speed, .climb = 0.0});
    const std::vector<double> roll =
        RunRoll(2.0, trim.prop_speed, 31, speed, "controller: {duct: {mode: feedforward}}\n");
    const double rate = std::log(RollAmplitude(roll, 25.0) / RollAmplitude(roll, 5.0)) / 20.0;
    const double predicted = RollPairGrowth(plant, trim);
    std::printf("  U = %g m/s: roll amplitude rate simulated %.4g 1/s, linear %.4g 1/s\n", speed, rate, predicted);
    EXPECT_EQ(rate > 0.0, speed > 1.5) << speed;
    // The quadratic roll damping k2 p|p|, absent from the linear model at p = 0, slows the growth.
    EXPECT_NEAR(rate, predicted, 0.01) << speed;
  }
}

}  // namespace
}  // namespace swan

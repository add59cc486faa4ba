// The linear heading loop against the nonlinear closed-loop simulation (docs/linearization.md §6):
// the growing oscillation of the paper's gains.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis_test_util.hpp"
#include "swan/analysis/attitude_loops.hpp"
#include "swan/common/angles.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {
namespace {

struct Trace {
  std::vector<double> t, heading;
};

class HeadingSink final : public TelemetrySink {
 public:
  explicit HeadingSink(Trace& out) : out_(out) {}
  void Write(const TelemetryRow& row) override {
    out_.t.push_back(row[static_cast<int>(Col::kT)]);
    out_.heading.push_back(row[static_cast<int>(Col::kHeading)]);
  }

 private:
  Trace& out_;
};

// Level flight at 1 m/s along X0, the heading block's gains as given, the pitch block's defaults,
// no slip compensation (so the heading set-point is the bearing of the waypoint), ideal sensors.
// The first waypoint lies ahead (20 m); the second 2 km on, 1° to the left of X0, so that the
// set-point steps by step_deg when the first is reached. `start_deg` is the initial heading.
Trace RunHeading(const std::string& heading_gains, int duration, double start_deg, double step_deg = 1.0) {
  const double far = 2000.0, off = far * std::tan(DegToRad(step_deg));
  const std::string yaml =
      "name: heading_step\n"
      "initial: {position: [0, 0, 0], heading_deg: " +
      std::to_string(start_deg) +
      ", pitch_deg: 0, speed: 1}\n"
      "mission:\n"
      "  type: waypoints\n"
      "  waypoints: {points: [[20, 0, 0], [" +
      std::to_string(20.0 + far) + ", 0, " + std::to_string(-off) +
      "]], speed: 1, acceptance: 1}\n"
      "controller:\n"
      "  guidance: {slip_compensation: false}\n"
      "  attitude:\n"
      "    heading: " +
      heading_gains +
      "\n"
      "simulation: {duration: " +
      std::to_string(duration) + ", record_rate: 100}\n";
  const ScenarioModel model = LoadAndBuildScenarioText(yaml, "heading_step", {});
  Trace tr;
  HeadingSink sink(tr);
  const RunResult r = RunScenario(model, &sink);
  EXPECT_NE(r.status, RunStatus::kDiverged) << r.message;
  return tr;
}

TEST(AttitudeSim, PaperGainsOscillateNearThePredictedPeriod) {
  // Prediction: the unstable pair of the sampled linear loop (with servo lag and delay).
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  const AttitudeParams paper = AttitudeParams::Paper();
  double growth = 0.0, omega = 0.0;
  for (std::complex<double> p : Poles(DiscreteAttitudeLoop(lin, AttitudeAxis::kHeading, paper.heading, {})))
    if (p.real() > growth) {
      growth = p.real();
      omega = std::abs(p.imag());
    }
  const double predicted = 2.0 * M_PI / omega;
  // Started 0.001° off the bearing, so that a few periods pass before the amplitude saturates.
  const Trace tr = RunHeading("{t1: 0.02, t2: 0.06, k_y: 10}", 60, 0.001);
  // Upward zero crossings of the heading (set-point ≈ 0): periods while |φ| < 2° (linear regime)
  // and over the last 20 s (limit cycle).
  std::vector<double> ups, ups_small;
  double amp_late = 0.0, amp = 0.0;
  for (std::size_t k = 1; k < tr.t.size(); ++k) {
    amp = std::max(amp, std::abs(tr.heading[k]));
    if (tr.heading[k - 1] < 0.0 && tr.heading[k] >= 0.0) {
      ups.push_back(tr.t[k]);
      if (amp < DegToRad(2.0)) ups_small.push_back(tr.t[k]);
    }
    if (tr.t[k] > 40.0) amp_late = std::max(amp_late, std::abs(tr.heading[k]));
  }
  ASSERT_GE(ups_small.size(), 2u);
  ASSERT_GE(ups.size(), 6u);
  const double linear = (ups_small.back() - ups_small.front()) / static_cast<double>(ups_small.size() - 1);
  const double late = (ups.back() - ups[ups.size() - 4]) / 3.0;
  std::printf(
      "paper gains: predicted period %.3f s (growth %.3f 1/s); measured %.3f s over %zu periods below 2 deg, "
      "limit cycle %.3f s, amplitude %.1f deg after 40 s\n",
      predicted, growth, linear, ups_small.size() - 1, late, RadToDeg(amp_late));
  EXPECT_GT(amp_late, DegToRad(10.0));  // it grows from 0.001°: unstable, as predicted
  EXPECT_NEAR(linear, predicted, 0.1 * predicted);
  EXPECT_GT(late, 1.3 * linear);  // saturation lengthens the limit cycle
}

}  // namespace
}  // namespace swan

// Wrist kinematics cost: closed-form IK, the three-term command, FK warm and cold, Jacobian,
// singularity measures and the model build. Targets (docs/wrist.md): IK well under 1 µs, warm FK
// a few IK costs.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "swan/wrist/thrust.hpp"
#include "swan/wrist/wrist.hpp"

namespace {

using namespace swan;

constexpr int kPoses = 64;

struct Poses {
  std::array<Mat3, kPoses> R;
  std::array<Vec3, kPoses> theta;
  std::array<Deflection, kPoses> d;
  std::array<double, kPoses> sigma;
};

const WristModel& Model() {
  static const WristModel m = WristModel::Build(WristParams{});
  return m;
}

// Deterministic spread of poses inside the 35° cone (golden-angle azimuths, all torsions).
const Poses& Samples() {
  static const Poses p = [] {
    Poses out;
    for (int k = 0; k < kPoses; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const double tilt = DegToRad(35.0) * std::sqrt((k + 0.5) / kPoses);
      const double a = 2.39996323 * k, sigma = 0.7 * k;
      out.R[i] = TiltTorsion(a, tilt, sigma);
      out.theta[i] = SolveIk(Model(), out.R[i]).theta;
      out.d[i] = ToDeflection({tilt, a});
      out.sigma[i] = sigma;
    }
    return out;
  }();
  return p;
}

// Runs `f(k)` once per iteration over the sample poses k = 0, 1, ... (cycling), and keeps its
// result alive.
template <class F>
void OverPoses(benchmark::State& state, F&& f) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(i));
    i = (i + 1) % kPoses;
  }
}

void BM_Ik(benchmark::State& state) {
  const Poses& p = Samples();
  OverPoses(state, [&](std::size_t i) { return SolveIk(Model(), p.R[i], &p.theta[i]); });
}
BENCHMARK(BM_Ik);

void BM_ThrustIk(benchmark::State& state) {
  const Poses& p = Samples();
  OverPoses(state, [&](std::size_t i) { return SolveThrustIk(Model(), p.d[i], p.sigma[i], 0.01, &p.theta[i]); });
}
BENCHMARK(BM_ThrustIk);

void BM_FkWarm(benchmark::State& state) {
  // Warm start from the pose of one servo tick earlier: 0.2° of motion.
  const Poses& p = Samples();
  std::array<Mat3, kPoses> guess;
  for (std::size_t k = 0; k < kPoses; ++k)
    guess[k] = Eigen::AngleAxisd(DegToRad(0.2), Vec3(1, 2, 3).normalized()) * p.R[k];
  OverPoses(state, [&](std::size_t i) { return SolveFk(Model(), p.theta[i], &guess[i]); });
}
BENCHMARK(BM_FkWarm);

void BM_FkCold(benchmark::State& state) {
  const Poses& p = Samples();
  OverPoses(state, [&](std::size_t i) { return SolveFk(Model(), p.theta[i]); });
}
BENCHMARK(BM_FkCold);

void BM_Jacobian(benchmark::State& state) {
  const Poses& p = Samples();
  OverPoses(state, [&](std::size_t i) { return CalcJacobian(Model(), p.theta[i], p.R[i]); });
}
BENCHMARK(BM_Jacobian);

void BM_JointTorques(benchmark::State& state) {
  const Poses& p = Samples();
  const Vec3 m_s(0.3, -0.2, 2.0);
  OverPoses(state, [&](std::size_t i) { return CalcJointTorques(Model(), p.theta[i], p.R[i], m_s); });
}
BENCHMARK(BM_JointTorques);

void BM_Singularity(benchmark::State& state) {
  const Poses& p = Samples();
  OverPoses(state, [&](std::size_t i) { return CalcSingularity(Model(), p.theta[i], p.R[i]); });
}
BENCHMARK(BM_Singularity);

void BM_Build(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(WristModel::Build(WristParams{}));
}
BENCHMARK(BM_Build)->Unit(benchmark::kMicrosecond);

void BM_PropellerSpeedForThrust(benchmark::State& state) {
  const PropellerCoefficients c;
  double T = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(PropellerSpeedForThrust(c, T));
    T = -T;
  }
}
BENCHMARK(BM_PropellerSpeedForThrust);

}  // namespace

BENCHMARK_MAIN();

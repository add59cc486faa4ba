// One servo loop closed around ONE of the plant's DC drives (swan::plant StepDrive: R, L, K_ω,
// K_m, J, gear, viscous and Karnopp stick-slip friction), unloaded. The drive is the plant's own
// code, not a test-local copy. math.md §5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "swan/control/servo.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

constexpr double kServoDt = 5e-4;  // 2 kHz servo; the drive runs 4 sub-steps per tick

PlantModel DriveModel() {
  PlantNumerics num;
  num.dt = kServoDt;
  num.motor_substeps = 4;
  return PlantModel::Build(HullParams{}, PropellerParams{}, DuctParams{}, DriveParams{}, EnvironmentParams{}, num,
                           WristModel::Build(WristParams{}));
}

struct LoopTrace {
  double max_error_after{0.0};  ///< max |θ* − θ| over t ≥ t_eval [rad]
  double final_error{0.0};      ///< θ* − θ at the end [rad]
  double overshoot{0.0};        ///< max (θ − θ*_final) beyond the target, for steps [rad]
  int sign_changes_after{0};    ///< voltage sign changes over t ≥ t_eval
};

// Runs the loop for `seconds`; the reference and its rate are functions of time.
LoopTrace RunLoop(const ServoParams& sp, const std::function<double(double)>& ref,
                  const std::function<double(double)>& ref_rate, double seconds, double t_eval) {
  const PlantModel pm = DriveModel();
  const ControllerModelParams cm;
  const double gear = pm.drives().gear_ratio;
  const int substeps = pm.numerics().motor_substeps;
  MotorState ms;
  ms.stuck = true;
  ServoState st;
  double theta_m = 0.0;  // motor shaft angle; joint angle θ = θ_m / i_g
  LoopTrace tr;
  double last_sign = 0.0;
  const int steps = static_cast<int>(std::lround(seconds / kServoDt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kServoDt;
    const double theta = theta_m / gear;
    const ServoOutput o = StepServo(sp, cm, ref(t), ref_rate(t), theta, kServoDt, st);
    if (t >= t_eval) {
      tr.max_error_after = std::max(tr.max_error_after, std::abs(o.error));
      const double sgn = o.voltage > 0.0 ? 1.0 : (o.voltage < 0.0 ? -1.0 : 0.0);
      if (sgn != 0.0 && last_sign != 0.0 && sgn != last_sign) ++tr.sign_changes_after;
      if (sgn != 0.0) last_sign = sgn;
    }
    tr.overshoot = std::max(tr.overshoot, theta - ref(seconds));
    tr.final_error = o.error;
    for (int j = 0; j < substeps; ++j) theta_m += StepDrive(pm, o.voltage, 0.0, ms);
  }
  return tr;
}

ServoParams Compensation(bool friction, bool back_emf) {
  ServoParams p;
  p.friction_compensation = friction;
  p.back_emf_feedforward = back_emf;
  return p;
}

const double kAmp = DegToRad(10.0);
const double kW = kTwoPi * 0.5;
double SineRef(double t) { return kAmp * std::sin(kW * t); }
double SineRate(double t) { return kAmp * kW * std::cos(kW * t); }

TEST(ServoLoop, StepSettlesInsideTheFrictionDeadBand) {
  const double step = DegToRad(5.0);
  const LoopTrace tr = RunLoop(
      ServoParams{}, [&](double) { return step; }, [](double) { return 0.0; }, 1.0, 0.4);
  // A stuck motor needs more than M_s R / K_m = 0.2 V to break away, i.e. 0.2/k_y of error.
  const double dead_band = 0.01 * 0.4 / 0.02 / 400.0;
  std::printf("step 5 deg: overshoot %.4f deg, max |e| after 0.4 s %.5f deg (dead band %.5f deg)\n",
              RadToDeg(tr.overshoot), RadToDeg(tr.max_error_after), RadToDeg(dead_band));
  EXPECT_LE(std::abs(tr.final_error), dead_band * 1.0001);
  EXPECT_LE(tr.max_error_after, dead_band * 1.0001);
  EXPECT_LT(tr.overshoot, 0.3 * step);
}

TEST(ServoLoop, SineTrackingErrorIsBelowHalfADegreeWithCompensation) {
  const LoopTrace on = RunLoop(Compensation(true, true), SineRef, SineRate, 4.0, 2.0);
  std::printf("sine 10 deg 0.5 Hz, friction + back-EMF feed-forward: max error %.4f deg\n",
              RadToDeg(on.max_error_after));
  EXPECT_LT(on.max_error_after, DegToRad(0.5));  // paper §5: below 0.5° with compensation
}

TEST(ServoLoop, CompensationMeasurablyReducesTheSineErrorUnderFriction) {
  const LoopTrace none = RunLoop(Compensation(false, false), SineRef, SineRate, 4.0, 2.0);
  const LoopTrace fric = RunLoop(Compensation(true, false), SineRef, SineRate, 4.0, 2.0);
  const LoopTrace both = RunLoop(Compensation(true, true), SineRef, SineRate, 4.0, 2.0);
  std::printf("sine max error: none %.4f deg, friction %.4f deg, friction + back-EMF %.4f deg\n",
              RadToDeg(none.max_error_after), RadToDeg(fric.max_error_after), RadToDeg(both.max_error_after));
  EXPECT_LT(fric.max_error_after, 0.95 * none.max_error_after);
  EXPECT_LT(both.max_error_after, 0.5 * none.max_error_after);
}

TEST(ServoLoop, LowGainMakesCompensationMatterMore) {
  // math.md §5: at k_y = 50 compensation matters much more.
  ServoParams off = Compensation(false, false), on = Compensation(true, true);
  off.k_y = on.k_y = 50.0;
  const LoopTrace a = RunLoop(off, SineRef, SineRate, 4.0, 2.0);
  const LoopTrace b = RunLoop(on, SineRef, SineRate, 4.0, 2.0);
  std::printf("k_y = 50: none %.4f deg, friction + back-EMF %.4f deg\n", RadToDeg(a.max_error_after),
              RadToDeg(b.max_error_after));
  EXPECT_LT(b.max_error_after, 0.5 * a.max_error_after);
}

TEST(ServoLoop, NoChatterAtStandstillWithFriction) {
  // Hold a constant reference for 1 s after the move: the voltage must not dither.
  for (bool comp : {false, true}) {
    ServoParams p = Compensation(comp, comp);
    // Also with the integral: it must not limit-cycle against the stiction. (t_i = 0.05 s does:
    // 14 sign changes and a 4° swing, the loop's phase margin is gone.)
    p.t_i = 0.1;
    const double target = DegToRad(2.0);
    const LoopTrace tr = RunLoop(
        p, [&](double t) { return t < 0.5 ? target * t / 0.5 : target; },
        [&](double t) { return t < 0.5 ? target / 0.5 : 0.0; }, 2.0, 1.0);
    std::printf("standstill (compensation %d): %d voltage sign changes in 1 s, max |e| %.5f deg\n", comp ? 1 : 0,
                tr.sign_changes_after, RadToDeg(tr.max_error_after));
    EXPECT_LE(tr.sign_changes_after, 2);
  }
}

}  // namespace
}  // namespace swan

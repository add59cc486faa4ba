// The closed loop (DESIGN.md "Data flow of one mission"): sensors -> controller (two rates) ->
// plant step -> metrics -> telemetry, in fixed plant steps with integer rate ratios.
#include "swan/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/control/onboard.hpp"
#include "swan/control/vehicle_controller.hpp"
#include "swan/nav/navigation_filter.hpp"
#include "swan/wrist/thrust.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/step.hpp"

namespace swan {

std::string_view ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kTimeUp: return "finished";
    case RunStatus::kMissionFailed: return "mission_failed";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kFkFailed: return "fk_failed";
    case RunStatus::kWallTimeout: return "wall_timeout";
    case RunStatus::kDegradedUnreachable: return "degraded_unreachable";
  }
  return "unknown";
}

std::string_view ToString(ControlLevel level) {
  switch (level) {
    case ControlLevel::kScenario: return "scenario";
    case ControlLevel::kVehicle: return "vehicle";
    case ControlLevel::kDrive: return "drive";
    case ControlLevel::kCustom: return "custom";
  }
  return "unknown";
}

namespace {

constexpr double kExplodingSpeed = 1e3;  // [m/s] or [rad/s]: far beyond anything physical here
constexpr double kExplodingDistance = 1e6;  // [m]: ten times the workspace of swan/common/ranges.hpp

/// printf-style text into `out`, which keeps its capacity (no allocation when it was reserved
/// large enough).
void FmtInto(std::string& out, const char* fmt, double a, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  out.assign(buf);
}

std::string Fmt(const char* fmt, double a, double b = 0.0) {
  std::string out;
  FmtInto(out, fmt, a, b);
  return out;
}

/// The thrust axis the controller asked for, in body axes: its roll-free axis t_free (math.md
/// §3.4, D2) turned by the hull's roll ϑ, Rx(−ϑ)·t_free. cos ϑ and sin ϑ come from the attitude
/// itself (ϑ = atan2(−R₁₂, R₁₁), the Euler convention of EulerFromRotation), which spares a sincos
/// per servo tick.
Vec3 ReferenceAxisBody(const Vec3& t_free, const Quat& q_0b) {
  const double r11 = 1.0 - 2.0 * (q_0b.x() * q_0b.x() + q_0b.z() * q_0b.z());
  const double r12 = 2.0 * (q_0b.y() * q_0b.z() - q_0b.w() * q_0b.x());
  const double h = std::sqrt(r11 * r11 + r12 * r12);
  if (!(h > 1e-12)) return t_free;  // pitch ±90°: the roll is not defined (EulerFromRotation: 0)
  return RollFreeAxisToBody(t_free, r11 / h, -r12 / h);
}

/// Statistics gathered during the run.
class MetricsAccumulator {
 public:
  /// `estimated`: the controllers fly on the filter's estimate, so its error is accumulated (with
  /// the truth as the navigation solution the nav_* metrics are 0 and nothing is computed).
  MetricsAccumulator(const ScenarioParams& p, double duration, bool estimated)
      : p_(&p), steady_start_(duration - p.metrics.roll_steady_window), estimated_(estimated) {}

  void Update(double t, double dt, const PlantState& s, const PlantOutputs& out,
              const SensorData& meas, const NavigationState& nav, const ControlTelemetry& c,
              double axis_error) {
    if (estimated_) {  // estimation error of the navigation solution the controllers used
      nav_position_.Add((nav.p_0G - s.p_0G).norm());
      nav_velocity_.Add((nav.v_b - s.v_b).norm());
      nav_heading_.Add(RadToDeg(WrapPi(nav.heading - meas.heading)));
      nav_tilt_.Add(RadToDeg(std::max(std::abs(nav.pitch - meas.pitch), std::abs(WrapPi(nav.roll - meas.roll)))));
      nav_current_.Add((nav.current_0 - out.current_0).norm());
    }
    const MetricsParams& mp = p_->metrics;
    if (t >= mp.axis_error_start) axis_error_.Add(RadToDeg(axis_error));
    const double roll_deg = RadToDeg(meas.roll);
    roll_all_.Add(roll_deg);
    if (t >= steady_start_) roll_steady_.Add(roll_deg);
    if (t >= mp.roll_peak_start && t <= mp.roll_peak_end) roll_peak_.Add(roll_deg);
    if (t >= mp.cross_track_start) cross_track_.Add(c.cross_track);
    if (p_->mission.type == MissionType::kDock) UpdateDock(t, s, meas, c.holding);
    path_length_ += (s.q_0b * s.v_b).norm() * dt;
    thrust_.Add(out.thrust);
    if (c.fault_class == 1 || c.fault_class == 2) roll_degraded_.Add(roll_deg);
  }
  double roll_degraded_max_abs() const { return roll_degraded_.max_abs; }

  void Finish(const PlantState& s, const SensorData& meas, double t_end, RunResult& r) const {
    auto add = [&r](std::string_view name, double value, std::string_view unit) {
      r.metrics.push_back({name, value, unit});
    };
    add("axis_error_max_deg", axis_error_.max_abs, "deg");
    add("axis_error_rms_deg", axis_error_.rms(), "deg");
    add("roll_max_abs_deg", roll_all_.max_abs, "deg");
    add("roll_steady_mean_deg", roll_steady_.mean(), "deg");
    add("roll_steady_max_abs_deg", roll_steady_.max_abs, "deg");
    add("roll_peak_abs_deg", roll_peak_.max_abs, "deg");
    add("thrust_mean_N", thrust_.mean(), "N");
    add("path_length_m", path_length_, "m");
    add("final_x_m", s.p_0G.x(), "m");
    add("final_y_m", s.p_0G.y(), "m");
    add("final_z_m", s.p_0G.z(), "m");
    add("final_speed_mps", s.v_b.norm(), "m/s");
    add("final_heading_deg", RadToDeg(meas.heading), "deg");
    add("final_pitch_deg", RadToDeg(meas.pitch), "deg");
    const MissionParams& mp = p_->mission;
    if (mp.type == MissionType::kDock) {
      // Worst over the last hold window (from the last arrival to the end of the run), or the
      // last sample when the vehicle never arrived (docs/telemetry.md).
      const DockSample last = DockErrors(s, meas);
      const bool held = arrival_time_ >= 0.0;
      add("dock_position_error_m", held ? hold_worst_.position : last.position, "m");
      add("dock_final_speed_mps", held ? hold_worst_.speed : last.speed, "m/s");
      add("dock_heading_error_deg", held ? hold_worst_.heading : last.heading, "deg");
      add("dock_time_s", t_end, "s");
      add("dock_arrival_time_s", held ? arrival_time_ : 0.0, "s");
      add("dock_arrival_position_error_m", held ? arrival_.position : last.position, "m");
      add("dock_arrival_speed_mps", held ? arrival_.speed : last.speed, "m/s");
      add("dock_arrival_heading_error_deg", held ? arrival_.heading : last.heading, "deg");
      add("dock_hold_time_s", held ? hold_end_ - arrival_time_ : 0.0, "s");
      add("dock_arrivals", arrivals_, "");
    }
    if (mp.type == MissionType::kPath || mp.type == MissionType::kWaypoints) {
      add("cross_track_max_m", cross_track_.max_abs, "m");
      add("cross_track_rms_m", cross_track_.rms(), "m");
    }
    add("nav_position_error_rms_m", nav_position_.rms(), "m");
    add("nav_position_error_max_m", nav_position_.max_abs, "m");
    add("nav_velocity_error_rms_mps", nav_velocity_.rms(), "m/s");
    add("nav_velocity_error_max_mps", nav_velocity_.max_abs, "m/s");
    add("nav_heading_error_rms_deg", nav_heading_.rms(), "deg");
    add("nav_heading_error_max_deg", nav_heading_.max_abs, "deg");
    add("nav_tilt_error_max_deg", nav_tilt_.max_abs, "deg");
    add("nav_current_error_rms_mps", nav_current_.rms(), "m/s");
    add("nav_current_error_max_mps", nav_current_.max_abs, "m/s");
  }

 private:
  struct DockSample {
    double position{0.0};  // |p − P0| [m]
    double speed{0.0};     // |v| [m/s]
    double heading{0.0};   // |φ − φ0| (constrained docking only) [deg]
  };
  DockSample DockErrors(const PlantState& s, const SensorData& meas) const {
    const DockParams& d = p_->mission.dock;
    return {(s.p_0G - d.target).norm(), s.v_b.norm(),
            d.constrained ? std::abs(RadToDeg(WrapPi(meas.heading - d.final_heading))) : 0.0};
  }
  void UpdateDock(double t, const PlantState& s, const SensorData& meas, bool holding) {
    if (!holding) {
      was_holding_ = false;
      return;
    }
    hold_end_ = t;
    const DockSample e = DockErrors(s, meas);
    if (!was_holding_) {  // an arrival: a new hold window starts
      was_holding_ = true;
      arrival_time_ = t;
      arrival_ = e;
      hold_worst_ = e;
      ++arrivals_;
      return;
    }
    hold_worst_.position = std::max(hold_worst_.position, e.position);
    hold_worst_.speed = std::max(hold_worst_.speed, e.speed);
    hold_worst_.heading = std::max(hold_worst_.heading, e.heading);
  }
  bool was_holding_{false};
  double arrival_time_{-1.0};
  double hold_end_{0.0};  // last sample of the last hold window [s]
  int arrivals_{0};
  DockSample arrival_{};
  DockSample hold_worst_{};

  const ScenarioParams* p_;  // a pointer, so a reset can assign a fresh accumulator
  double steady_start_;
  bool estimated_;
  RunningStats axis_error_, roll_all_, roll_steady_, roll_peak_, cross_track_, thrust_, roll_degraded_;
  RunningStats nav_position_, nav_velocity_, nav_heading_, nav_tilt_, nav_current_;
  double path_length_{0.0};
};

void FillRow(const PlantModel& pm, double t, const PlantState& s, const PlantScratch& w, const PlantOutputs& out,
             const SensorData& meas, const NavigationState& nav, const ControlTelemetry& c, const ActuatorCommand& cmd,
             double axis_error, TelemetryRow& row) {
  auto set = [&row](Col col, double x) { row[static_cast<std::size_t>(col)] = x; };
  set(Col::kT, t);
  set(Col::kX, s.p_0G.x());
  set(Col::kY, s.p_0G.y());
  set(Col::kZ, s.p_0G.z());
  set(Col::kU, s.v_b.x());
  set(Col::kV, s.v_b.y());
  set(Col::kW, s.v_b.z());
  set(Col::kP, s.w_b.x());
  set(Col::kQ, s.w_b.y());
  set(Col::kR, s.w_b.z());
  set(Col::kHeading, meas.heading);
  set(Col::kPitch, meas.pitch);
  set(Col::kRoll, meas.roll);
  set(Col::kThrust, out.thrust);
  set(Col::kPropSpeed, s.prop_speed);
  const Deflection live = ThrustDeflection(w);
  set(Col::kDeltaD, live.delta_d);
  set(Col::kDeltaR, live.delta_r);
  set(Col::kDeltaDRef, c.delta_d_ref);
  set(Col::kDeltaRRef, c.delta_r_ref);
  set(Col::kDuctAngle, DuctAngle(pm, s, w));
  set(Col::kTheta1, s.theta.x());
  set(Col::kTheta2, s.theta.y());
  set(Col::kTheta3, s.theta.z());
  set(Col::kTheta1Ref, c.theta_ref.x());
  set(Col::kTheta2Ref, c.theta_ref.y());
  set(Col::kTheta3Ref, c.theta_ref.z());
  set(Col::kHeadingRef, c.heading_ref);
  set(Col::kPitchRef, c.pitch_ref);
  set(Col::kSpeedRef, c.speed_ref);
  set(Col::kThrustRef, c.thrust_ref);
  set(Col::kPropSpeedRef, cmd.prop_speed);
  set(Col::kDuctRate, out.duct_rate);
  set(Col::kDuctAngleRef, c.duct_angle_ref);
  set(Col::kDuctRateRef, c.duct_rate_ref);
  set(Col::kPropTorque, out.prop_torque);
  set(Col::kDuctTorque, out.duct_torque);
  set(Col::kVolt1, out.motor_voltage.x());
  set(Col::kVolt2, out.motor_voltage.y());
  set(Col::kVolt3, out.motor_voltage.z());
  set(Col::kCurrent1, s.motor[0].current);
  set(Col::kCurrent2, s.motor[1].current);
  set(Col::kCurrent3, s.motor[2].current);
  set(Col::kAxisError, axis_error);
  set(Col::kCrossTrack, c.cross_track);
  set(Col::kLeg, c.leg);
  set(Col::kSpeed, s.v_b.norm());
  set(Col::kCurrentX, out.current_0.x());
  set(Col::kCurrentY, out.current_0.y());
  set(Col::kCurrentZ, out.current_0.z());
  // The estimate and its error, estimate − truth (angles wrapped into (−π, π]).
  const std::array<double, 12> est{nav.p_0G.x(), nav.p_0G.y(), nav.p_0G.z(), nav.v_b.x(), nav.v_b.y(), nav.v_b.z(),
                                   nav.heading, nav.pitch, nav.roll,
                                   nav.current_0.x(), nav.current_0.y(), nav.current_0.z()};
  const std::array<double, 12> truth{s.p_0G.x(), s.p_0G.y(), s.p_0G.z(), s.v_b.x(), s.v_b.y(), s.v_b.z(),
                                     meas.heading, meas.pitch, meas.roll,
                                     out.current_0.x(), out.current_0.y(), out.current_0.z()};
  const auto est0 = static_cast<std::size_t>(Col::kXEst), err0 = static_cast<std::size_t>(Col::kXErr);
  for (std::size_t i = 0; i < est.size(); ++i) {
    row[est0 + i] = est[i];
    const double e = est[i] - truth[i];
    row[err0 + i] = i >= 6 && i < 9 ? WrapPi(e) : e;
  }
  set(Col::kNavHealth, static_cast<double>(nav.health));
  set(Col::kFaultDrive, c.fault_drive);
  set(Col::kFaultClass, c.fault_class);
}

/// The filter's water-velocity model: the hull's mass, added mass and quadratic drag.
NavVehicleModel NavModelFromHull(const HullParams& h) {
  NavVehicleModel m;
  m.mass = h.mass;
  m.added_mass = h.added_mass;
  m.drag = Vec3(h.d2x, h.d2y, h.d2z);
  return m;
}

/// The launch state the filter starts from: the truth at t = 0 moved by the navigation block's
/// initial errors, with its initial sigmas.
NavigationState InitialGuess(const NavParams& np, const SensorData& truth) {
  NavigationState g = truth;
  g.p_0G += np.initial_position_error;
  g.heading = WrapPi(g.heading + np.initial_heading_error);
  g.v_water_b = truth.v_b;  // the launch is in still water as far as the vehicle knows
  g.current_0 = Vec3::Zero();
  g.sigma_p = Vec3::Constant(np.initial_position_sigma);
  g.sigma_v = Vec3::Constant(np.initial_velocity_sigma);
  g.sigma_attitude = Vec3(np.initial_heading_sigma, np.initial_tilt_sigma, np.initial_tilt_sigma);
  g.sigma_current = Vec3::Constant(np.initial_current_sigma);
  return g;
}

bool Exploding(const PlantState& s) {
  return !(s.v_b.norm() < kExplodingSpeed) || !(s.w_b.norm() < kExplodingSpeed) ||
         !(s.p_0G.squaredNorm() < kExplodingDistance * kExplodingDistance);
}

}  // namespace

/// Everything one run keeps between steps: the locals of the loop RunScenario used to be.
struct Simulation::Impl {
  Impl(const ScenarioModel& model, TelemetrySink* telemetry_sink, ControlLevel control_level,
       std::unique_ptr<Controller> custom_controller)
      : m(model),
        sink(telemetry_sink),
        dt(model.params.simulation.numerics.dt),
        servo_dt(dt * static_cast<double>(model.servo_every)),
        vehicle_period(static_cast<double>(model.vehicle_every) * dt),
        thrust_gain(ThrustGain(model.params.controller.vehicle_model)),
        hold_steps(std::lround(model.params.simulation.scheduler.hold_after_complete / dt)),
        level(control_level),
        limits(CommandLimitsFrom(model.params.controller.tvc, model.params.controller.speed,
                                 model.params.controller.vehicle_model)),
        custom(std::move(custom_controller)),
        sensors(model.params.sensors, vehicle_period),
        metrics(model.params, model.params.simulation.scheduler.duration, false) {
    r.message.reserve(512);  // a terminal message is written inside Step without allocating
  }

  void Start(int sensor_seed) {
    const ScenarioParams& p = m.params;
    MakeControllerForLevel();
    s = MakeInitialState(m.plant, p.initial);
    w = MakeScratch(m.plant, s);
    out = PlantOutputs{};
    meas = Measure(m.plant, s, w, 0.0);  // the truth (telemetry, metrics)
    // What the controller sees: the drives' sensors at every servo sample and, from the navigation
    // filter at every vehicle tick, the navigation solution (the truth with the ideal profile).
    SensorParams sp = p.sensors;
    sp.seed = sensor_seed;
    sensors = SensorSuite(sp, vehicle_period);
    truth_nav = sensors.ideal();
    SensorData first = meas;
    sensors.ApplyDrive(first);
    samples = NavSamples{};
    std::unique_ptr<NavigationFilter> filter;
    if (!truth_nav) {
      // The filter starts from the launch state known at t = 0 with the navigation block's initial
      // sigmas (and its initial errors), then runs on the sensor samples alone.
      filter = std::make_unique<NavigationFilter>(p.navigation, NavSpecFromSensors(p.sensors), NavModelFromHull(p.vehicle));
      static_cast<NavigationState&>(first) = InitialGuess(p.navigation, meas);
    }
    onboard = std::make_unique<OnboardController>(*ctrl, std::move(filter), thrust_gain);
    cmd = ActuatorCommand{};
    metrics = MetricsAccumulator(p, p.simulation.scheduler.duration, !truth_nav);
    row = TelemetryRow{};
    r.status = RunStatus::kTimeUp;
    r.message.clear();
    r.plant_steps = r.servo_ticks = r.vehicle_ticks = r.rows = 0;
    r.metrics.clear();
    r.failed_criteria.clear();
    k = 0;
    // The step indices of the next servo tick and record (multiples of their periods; kept as
    // counters because an integer division per rate per step is measurable here). Vehicle ticks
    // are at the start of each Step().
    next_servo = 0;
    next_record = m.record_every;
    complete_at = -1;
    recorded_last = false;
    ended = finished = false;

    onboard->Start(first);
    if (!Record(0.0)) End(RunStatus::kDiverged, -1);
  }

  /// A fresh controller at every start (the caller's own is started again instead).
  void MakeControllerForLevel() {
    vehicle_level = nullptr;
    drive_level = nullptr;
    switch (level) {
      case ControlLevel::kScenario: owned = MakeController(m); break;
      case ControlLevel::kVehicle: {
        auto c = std::make_unique<VehicleLevelController>(m.wrist, m.params.controller.tvc, limits);
        vehicle_level = c.get();
        owned = std::move(c);
        break;
      }
      case ControlLevel::kDrive: {
        auto c = std::make_unique<DriveLevelController>(limits);
        drive_level = c.get();
        owned = std::move(c);
        break;
      }
      case ControlLevel::kCustom: break;
    }
    ctrl = level == ControlLevel::kCustom ? custom.get() : owned.get();
  }

  double AxisErrorNow() {
    const Vec3 t_ref = ReferenceAxisBody(onboard->reference_axis_free(), s.q_0b);
    return std::acos(std::clamp(t_ref.dot(FkThrustAxisBody(w.R_sp)), -1.0, 1.0));
  }

  /// Writes the telemetry row of time t. A row with a non-finite value is not written: false,
  /// and the caller ends the run as diverged (no output may hold nan or inf).
  [[nodiscard]] bool Record(double t) {
    if (sink == nullptr) return true;
    FillRow(m.plant, t, s, w, out, meas, onboard->seen(), ctrl->telemetry(), cmd, AxisErrorNow(), row);
    const auto bad = std::find_if(row.begin(), row.end(), [](double x) { return !std::isfinite(x); });
    if (bad != row.end()) {
      FmtInto(r.message, "telemetry column %.0f became non-finite at t = %.6g s",
              static_cast<double>(bad - row.begin()), t);
      r.message += " (";
      r.message += kColumnNames[static_cast<std::size_t>(bad - row.begin())];
      r.message += ")";
      return false;
    }
    sink->Write(row);
    ++r.rows;
    return true;
  }

  bool done() const { return ended || finished || k >= m.total_steps; }
  RunStatus status() const {
    if (ended) return r.status;
    return complete_at >= 0 ? RunStatus::kCompleted : RunStatus::kTimeUp;
  }
  StepResult Result() const { return {status(), done(), static_cast<double>(k) * dt}; }

  /// Ends the run with `status` after plant step `k` (the loop's index).
  void End(RunStatus status, long step) {
    r.status = status;
    ended = true;
    k = step + 1;
  }

  StepResult Step() {
    if (done()) return Result();
    // The vehicle tick at the start of the period, on what arrives from the sensors now.
    if (!truth_nav) sensors.Sample(k / m.vehicle_every, static_cast<double>(k) * dt, meas, samples);
    onboard->TickVehicle(samples);
    ++r.vehicle_ticks;

    const SchedulerParams& sc = m.params.simulation.scheduler;
    const long end = std::min(k + m.vehicle_every, m.total_steps);
    for (long j = k; j < end; ++j) {
      if (j == next_servo) {
        onboard->TickServo(cmd);
        ++r.servo_ticks;
        next_servo += m.servo_every;
      }
      const bool servo_sample = j + 1 == next_servo;  // the controller samples next at step j + 1
      const StepStatus st = StepPlant(m.plant, cmd, s, w, &out);
      ++r.plant_steps;
      const double t = static_cast<double>(j + 1) * dt;
      meas = Measure(m.plant, s, w, t);
      if (servo_sample) {
        // The drives' sensors (and, with the ideal profile, the true navigation state with the
        // water current) as the controller samples them next.
        drive_in = meas;
        sensors.ApplyDrive(drive_in);
        onboard->SetDriveSensors(drive_in);
        if (truth_nav) {
          drive_in.current_0 = out.current_0;
          drive_in.v_water_b = s.v_b - s.q_0b.conjugate() * out.current_0;
          onboard->SetNavigation(drive_in);
        }
      }
      recorded_last = false;

      if (st == StepStatus::kNonFinite || Exploding(s)) {
        FmtInto(r.message, "plant state became non-finite or exploded at t = %.6g s (plant step %.0f)", t,
                static_cast<double>(j + 1));
        End(RunStatus::kDiverged, j);
        return Result();
      }
      if (st == StepStatus::kFkFailed) {
        FmtInto(r.message, "wrist forward kinematics lost the working mode at t = %.6g s (step %.0f)", t,
                static_cast<double>(j + 1));
        End(RunStatus::kFkFailed, j);
        return Result();
      }
      // Metrics are sampled at the servo rate, at the same phase as the servo's own sampling, so
      // they do not change when the plant step is refined under a fixed control law.
      if (servo_sample) {
        metrics.Update(t, servo_dt, s, out, meas, onboard->seen(), ctrl->telemetry(), AxisErrorNow());
      }
      if (j + 1 == next_record) {
        if (!Record(t)) {
          End(RunStatus::kDiverged, j);
          return Result();
        }
        recorded_last = true;
        next_record += m.record_every;
      }

      const MissionState ms = ctrl->mission_state();
      if (ms == MissionState::kFailed) {
        FmtInto(r.message, "the controller reported a failed mission at t = %.6g s", t);
        const char* why = ctrl->failure_reason();
        if (why != nullptr && why[0] != '\0') {
          r.message += ": ";
          r.message += why;
        }
        End(RunStatus::kMissionFailed, j);
        return Result();
      }
      if (ms == MissionState::kDegradedUnreachable) {
        FmtInto(r.message, "the degraded mode cannot reach the target at t = %.6g s", t);
        r.message += ": ";
        r.message += ctrl->failure_reason();
        End(RunStatus::kDegradedUnreachable, j);
        return Result();
      }
      if (ms == MissionState::kComplete && complete_at < 0) complete_at = j + 1;
      if (complete_at >= 0 && sc.stop_when_complete && j + 1 >= complete_at + hold_steps) {
        End(RunStatus::kCompleted, j);
        return Result();
      }
      if (((j + 1) & 1023) == 0) {
        if (progress) progress(static_cast<double>(j + 1) / static_cast<double>(m.total_steps));
        if (clock && clock() - wall_start > sc.wall_time_limit) {
          FmtInto(r.message, "wall-clock limit of %.6g s exceeded at simulated t = %.6g s", sc.wall_time_limit, t);
          End(RunStatus::kWallTimeout, j);
          return Result();
        }
      }
    }
    k = end;
    return Result();
  }

  RunResult Finish() {
    if (finished) return result;
    RunResult& out_r = r;
    out_r.status = status();
    out_r.sim_time = static_cast<double>(k) * dt;
    // The last state is always in the telemetry, unless it is not finite.
    if (!recorded_last && k > 0 && !Record(out_r.sim_time)) out_r.status = RunStatus::kDiverged;
    metrics.Finish(s, meas, out_r.sim_time, out_r);
    FillFaultSummary(out_r);
    // A metric that is not finite is dropped and named: summary.json never holds null.
    for (auto it = out_r.metrics.begin(); it != out_r.metrics.end();) {
      if (std::isfinite(it->value)) {
        ++it;
        continue;
      }
      out_r.status = RunStatus::kDiverged;
      if (!out_r.message.empty()) out_r.message += "; ";
      out_r.message += "metric " + std::string(it->name) + " is not finite";
      it = out_r.metrics.erase(it);
    }

    const CriteriaParams& cr = m.params.criteria;
    auto check = [&out_r](double limit, std::string_view metric) {
      if (limit <= 0.0) return;
      for (const Metric& x : out_r.metrics) {
        if (x.name == metric && !(std::abs(x.value) <= limit)) {
          out_r.failed_criteria.push_back(std::string(metric) + " = " + Fmt("%.6g", x.value) +
                                          " exceeds " + Fmt("%.6g", limit));
        }
      }
    };
    check(cr.axis_error_max_deg, "axis_error_max_deg");
    check(cr.roll_steady_max_abs_deg, "roll_steady_max_abs_deg");
    check(cr.dock_position_error_m, "dock_position_error_m");
    check(cr.dock_final_speed_mps, "dock_final_speed_mps");
    check(cr.dock_heading_error_deg, "dock_heading_error_deg");
    check(cr.cross_track_max_m, "cross_track_max_m");
    out_r.wall_time = 0.0;
    ended = true;  // status() keeps the final status
    finished = true;
    result = out_r;
    return result;
  }

  /// The fault block of the summary, and the false-alarm statistics as metrics (sweeps read them).
  void FillFaultSummary(RunResult& out_r) const {
    FaultSummary& f = out_r.fault;
    f = FaultSummary{};
    const DriveParams& dp = m.params.drives;
    if (dp.fault_motor > 0) {
      f.injected_drive = dp.fault_motor;
      for (const auto& e : kDriveFaultNames) if (e.value == dp.fault_kind) f.injected_kind = std::string(e.name);
      f.injected_time = dp.fault_time;
      f.injected_torque_scale = dp.fault_kind == DriveFault::kSlowed ? dp.fault_torque_scale : 0.0;
    }
    const auto* vc = dynamic_cast<const VehicleController*>(ctrl);
    if (vc == nullptr || !vc->drive_monitor().params().enabled) return;
    f.monitored = true;
    const DriveMonitor& mon = vc->drive_monitor();
    const DriveDiagnosis& d = mon.diagnosis();
    if (d.kind != DriveFaultClass::kNone) {
      f.drive = d.drive + 1;
      for (const auto& e : kDriveFaultClassNames) if (e.value == d.kind) f.kind = std::string(e.name);
      f.time = d.time;
      f.torque_ratio = d.kind == DriveFaultClass::kWeak ? d.torque_ratio : 1.0;
    }
    f.roll_bound_deg = RadToDeg(mon.params().roll_max);
    f.tilt_limit_deg = RadToDeg(vc->tvc().wrist().tilt_limit());
    const HeldReachableSet& reach = vc->degraded_reachable_set();
    if (reach.leg >= 0) {
      f.held = true;
      f.prop_speed_max = vc->degraded_prop_speed_max();
      f.speed_max = vc->degraded_speed_max();
      f.held_angle = reach.theta_held;
      f.reach_tilt_min_deg = RadToDeg(reach.tilt_min_over_azimuths);
      f.reach_tilt_max_deg = RadToDeg(reach.tilt_max_over_azimuths);
      f.roll_max_abs_deg = metrics.roll_degraded_max_abs();
    }
    f.peak_runaway = mon.peaks().runaway;
    f.peak_stuck = mon.peaks().stuck;
    f.peak_weak = mon.peaks().weak;
    f.peak_runaway_time = mon.peaks().runaway_time;
    f.peak_stuck_time = mon.peaks().stuck_time;
    f.peak_weak_time = mon.peaks().weak_time;
    out_r.metrics.push_back({"fault_detected", d.kind == DriveFaultClass::kNone ? 0.0 : 1.0, ""});
    out_r.metrics.push_back({"fault_peak_runaway", f.peak_runaway, ""});
    out_r.metrics.push_back({"fault_peak_stuck", f.peak_stuck, ""});
    out_r.metrics.push_back({"fault_peak_weak", f.peak_weak, ""});
    out_r.metrics.push_back({"fault_peak_runaway_time", f.peak_runaway_time, ""});
    out_r.metrics.push_back({"fault_peak_stuck_time", f.peak_stuck_time, ""});
    out_r.metrics.push_back({"fault_peak_weak_time", f.peak_weak_time, ""});
    if (f.held) out_r.metrics.push_back({"fault_roll_max_abs_deg", f.roll_max_abs_deg, "deg"});
  }

  const ScenarioModel& m;
  TelemetrySink* sink;
  const double dt, servo_dt, vehicle_period, thrust_gain;
  const long hold_steps;
  const ControlLevel level;
  const CommandLimits limits;

  std::unique_ptr<Controller> custom;  // the caller's controller (kCustom)
  std::unique_ptr<Controller> owned;   // the controller made for the other levels
  Controller* ctrl{nullptr};           // the one in the loop
  VehicleLevelController* vehicle_level{nullptr};
  DriveLevelController* drive_level{nullptr};
  PlantState s{};
  PlantScratch w{};  // what the plant carries between steps (wrist pose, attitude angles, ...)
  PlantOutputs out{};
  SensorData meas{};
  SensorSuite sensors;
  bool truth_nav{true};
  std::unique_ptr<OnboardController> onboard;  // the vehicle side: filter and controller
  SensorData drive_in{};                        // scratch: what the controller samples next
  NavSamples samples{};
  ActuatorCommand cmd{};
  MetricsAccumulator metrics;
  TelemetryRow row{};

  RunResult r;       // status, message and counters so far
  RunResult result;  // what Finish returned
  long k{0};         // plant steps done
  long next_servo{0}, next_record{0}, complete_at{-1};
  bool recorded_last{false}, ended{false}, finished{false};

  ProgressFn progress;
  WallClockFn clock;
  double wall_start{0.0};
};

Simulation::Simulation(const ScenarioModel& m, TelemetrySink* sink, ControlLevel level) {
  if (level == ControlLevel::kCustom) {
    throw std::invalid_argument("Simulation: ControlLevel::kCustom needs the caller's Controller (the other constructor)");
  }
  impl_ = std::make_unique<Impl>(m, sink, level, nullptr);
  impl_->Start(m.params.sensors.seed);
}
Simulation::Simulation(const ScenarioModel& m, std::unique_ptr<Controller> controller, TelemetrySink* sink) {
  if (!controller) throw std::invalid_argument("Simulation: the caller's controller is null");
  impl_ = std::make_unique<Impl>(m, sink, ControlLevel::kCustom, std::move(controller));
  impl_->Start(m.params.sensors.seed);
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::Reset() { impl_->Start(impl_->m.params.sensors.seed); }
void Simulation::Reset(int sensor_seed) {
  if (sensor_seed < 0) throw std::invalid_argument("Simulation::Reset: the sensor seed must be >= 0");
  impl_->Start(sensor_seed);
}
void Simulation::SetVehicleCommand(const VehicleCommand& c) {
  if (impl_->vehicle_level == nullptr) {
    throw std::logic_error("Simulation::SetVehicleCommand: the control level is '" +
                           std::string(ToString(impl_->level)) + "', not 'vehicle'");
  }
  if (std::string why = impl_->vehicle_level->Set(c); !why.empty()) {
    throw std::invalid_argument("vehicle command refused: " + why);
  }
}
void Simulation::SetDriveCommand(const ActuatorCommand& c) {
  if (impl_->drive_level == nullptr) {
    throw std::logic_error("Simulation::SetDriveCommand: the control level is '" +
                           std::string(ToString(impl_->level)) + "', not 'drive'");
  }
  if (std::string why = impl_->drive_level->Set(c); !why.empty()) {
    throw std::invalid_argument("drive command refused: " + why);
  }
}
ControlLevel Simulation::control_level() const { return impl_->level; }
const CommandLimits& Simulation::command_limits() const { return impl_->limits; }
StepResult Simulation::Step() { return impl_->Step(); }
StepResult Simulation::StepFor(double seconds) {
  if (!(seconds > 0.0)) return impl_->Result();
  const double periods = std::round(seconds / impl_->vehicle_period);
  for (double n = 0.0; n < periods && !impl_->done(); n += 1.0) impl_->Step();
  return impl_->Result();
}
RunResult Simulation::Finish() { return impl_->Finish(); }
void Simulation::Watch(ProgressFn progress, WallClockFn clock, double wall_start) {
  impl_->progress = std::move(progress);
  impl_->clock = std::move(clock);
  impl_->wall_start = wall_start;
}
void Simulation::set_sink(TelemetrySink* sink) { impl_->sink = sink; }

bool Simulation::done() const { return impl_->done(); }
double Simulation::time() const { return static_cast<double>(impl_->k) * impl_->dt; }
RunStatus Simulation::status() const { return impl_->status(); }
const std::string& Simulation::message() const { return impl_->r.message; }
const ScenarioModel& Simulation::model() const { return impl_->m; }
const PlantState& Simulation::state() const { return impl_->s; }
const PlantScratch& Simulation::scratch() const { return impl_->w; }
const PlantOutputs& Simulation::outputs() const { return impl_->out; }
const SensorData& Simulation::truth() const { return impl_->meas; }
const SensorData& Simulation::sensors() const { return impl_->onboard->seen(); }
const NavigationState& Simulation::estimate() const { return impl_->onboard->seen(); }
const NavSamples& Simulation::last_samples() const { return impl_->samples; }
const ControlTelemetry& Simulation::control() const { return impl_->ctrl->telemetry(); }
const ActuatorCommand& Simulation::command() const { return impl_->cmd; }
long Simulation::plant_steps() const { return impl_->r.plant_steps; }
long Simulation::servo_ticks() const { return impl_->r.servo_ticks; }
long Simulation::vehicle_ticks() const { return impl_->r.vehicle_ticks; }
long Simulation::rows() const { return impl_->r.rows; }

RunResult RunScenario(const ScenarioModel& m, TelemetrySink* sink, const ProgressFn& progress,
                      const WallClockFn& wall_clock) {
  const WallClockFn now = wall_clock ? wall_clock : WallClockFn([] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  });
  const double wall_start = now();
  Simulation sim(m, sink);
  sim.Watch(progress, now, wall_start);
  while (!sim.done()) sim.Step();
  RunResult r = sim.Finish();
  r.wall_time = now() - wall_start;
  return r;
}

}  // namespace swan

// The closed loop (docs/code.md §1): sensors -> controller (two rates) ->
// plant step -> metrics -> telemetry, in fixed plant steps with integer rate ratios.
#include "swan/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/loop_internal.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/format.hpp"
#include "swan/control/onboard.hpp"
#include "swan/nav/navigation_filter.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/step.hpp"
#include "swan/wrist/thrust.hpp"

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
    case RunStatus::kDegradedFailed: return "degraded_failed";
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

constexpr double kExplodingSpeed = 1e3;     // [m/s] or [rad/s]: far beyond anything physical here
constexpr double kExplodingDistance = 1e6;  // [m]: ten times the workspace of swan/common/ranges.hpp

/// The thrust axis the controller asked for, in body axes: the roll-free axis t_free it publishes
/// (ControlTelemetry::thrust_axis_ref, math.md §3.4, D2) turned by the hull's true roll ϑ, Rx(−ϑ)·t_free. cos ϑ and sin
/// ϑ come from the attitude itself (ϑ = atan2(−R₁₂, R₁₁), the Euler convention of EulerFromRotation), which spares a
/// sincos per servo tick.
Vec3 ReferenceAxisBody(const Vec3& t_free, const Quat& q_0b) {
  const double r11 = 1.0 - 2.0 * (q_0b.x() * q_0b.x() + q_0b.z() * q_0b.z());
  const double r12 = 2.0 * (q_0b.y() * q_0b.z() - q_0b.w() * q_0b.x());
  const double h = std::sqrt(r11 * r11 + r12 * r12);
  if (!(h > 1e-12)) return t_free;  // pitch ±90°: the roll is not defined (EulerFromRotation: 0)
  return RollFreeAxisToBody(t_free, r11 / h, -r12 / h);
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
      filter =
          std::make_unique<NavigationFilter>(p.navigation, NavSpecFromSensors(p.sensors), NavModelFromHull(p.vehicle));
      static_cast<NavigationState&>(first) = InitialGuess(p.navigation, meas);
    }
    onboard = std::make_unique<OnboardController>(*ctrl, std::move(filter), thrust_gain);
    cmd = ActuatorCommand{};
    metrics = sim_internal::MetricsAccumulator(p, p.simulation.scheduler.duration, !truth_nav);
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
    const Vec3 t_ref = ReferenceAxisBody(ctrl->telemetry().thrust_axis_ref, s.q_0b);
    return std::acos(std::clamp(t_ref.dot(FkThrustAxisBody(w.R_sp)), -1.0, 1.0));
  }

  /// Writes the telemetry row of time t. A row with a non-finite value is not written: false,
  /// and the caller ends the run as diverged (no output may hold nan or inf).
  [[nodiscard]] bool Record(double t) {
    if (sink == nullptr) return true;
    sim_internal::FillRow(m.plant, t, s, w, out, meas, onboard->seen(), ctrl->telemetry(), cmd, AxisErrorNow(), row);
    const auto bad = std::find_if(row.begin(), row.end(), [](double x) { return !std::isfinite(x); });
    if (bad != row.end()) {
      PrintfInto(r.message, "telemetry column %.0f became non-finite at t = %.6g s",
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

    const long end = std::min(k + m.vehicle_every, m.total_steps);
    for (long j = k; j < end; ++j) {
      if (!StepOnce(j)) return Result();
    }
    k = end;
    return Result();
  }

  /// Plant step j of the loop, with the servo tick, samples, telemetry and checks that fall on it;
  /// false when the run ended there.
  bool StepOnce(long j) {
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
    if (servo_sample) SampleDrives();
    recorded_last = false;

    if (PlantFailed(st, j, t)) return false;
    // Metrics are sampled at the servo rate, at the same phase as the servo's own sampling, so
    // they do not change when the plant step is refined under a fixed control law.
    if (servo_sample) {
      metrics.Update(t, servo_dt, s, out, meas, onboard->seen(), ctrl->telemetry(), AxisErrorNow());
    }
    if (j + 1 == next_record) {
      if (!Record(t)) {
        End(RunStatus::kDiverged, j);
        return false;
      }
      recorded_last = true;
      next_record += m.record_every;
    }
    return !MissionEnded(j, t) && !WatchExpired(j, t);
  }

  /// The drives' sensors (and, with the ideal profile, the true navigation state with the water
  /// current) as the controller samples them next.
  void SampleDrives() {
    drive_in = meas;
    sensors.ApplyDrive(drive_in);
    onboard->SetDriveSensors(drive_in);
    if (truth_nav) {
      drive_in.current_0 = out.current_0;
      drive_in.v_water_b = s.v_b - s.q_0b.conjugate() * out.current_0;
      onboard->SetNavigation(drive_in);
    }
  }

  /// Ends the run when plant step j (reaching time t) diverged or lost the wrist's working mode.
  bool PlantFailed(StepStatus st, long j, double t) {
    if (st == StepStatus::kNonFinite || Exploding(s)) {
      PrintfInto(r.message, "plant state became non-finite or exploded at t = %.6g s (plant step %.0f)", t,
                 static_cast<double>(j + 1));
      End(RunStatus::kDiverged, j);
      return true;
    }
    if (st == StepStatus::kFkFailed) {
      PrintfInto(r.message, "wrist forward kinematics lost the working mode at t = %.6g s (step %.0f)", t,
                 static_cast<double>(j + 1));
      End(RunStatus::kFkFailed, j);
      return true;
    }
    return false;
  }

  /// Ends the run when the controller reports a failed or unreachable mission, or after the hold
  /// that follows completion.
  bool MissionEnded(long j, double t) {
    const MissionState ms = ctrl->mission_state();
    if (ms == MissionState::kFailed) {
      PrintfInto(r.message, "the controller reported a failed mission at t = %.6g s", t);
      const char* why = ctrl->failure_reason();
      if (why != nullptr && why[0] != '\0') {
        r.message += ": ";
        r.message += why;
      }
      End(RunStatus::kMissionFailed, j);
      return true;
    }
    if (ms == MissionState::kDegradedUnreachable || ms == MissionState::kDegradedFailed) {
      const bool unreachable = ms == MissionState::kDegradedUnreachable;
      PrintfInto(r.message, "%s at t = %.6g s: %s",
                 unreachable ? "the degraded mode cannot reach the target" : "the mission failed in the degraded mode",
                 t, ctrl->failure_reason());
      End(unreachable ? RunStatus::kDegradedUnreachable : RunStatus::kDegradedFailed, j);
      return true;
    }
    if (ms == MissionState::kComplete && complete_at < 0) complete_at = j + 1;
    if (complete_at >= 0 && m.params.simulation.scheduler.stop_when_complete && j + 1 >= complete_at + hold_steps) {
      End(RunStatus::kCompleted, j);
      return true;
    }
    return false;
  }

  /// Every 1024 plant steps: reports the progress and ends the run past the wall-clock limit.
  bool WatchExpired(long j, double t) {
    if (((j + 1) & 1023) != 0) return false;
    if (progress) progress(static_cast<double>(j + 1) / static_cast<double>(m.total_steps));
    const double limit = m.params.simulation.scheduler.wall_time_limit;
    if (clock && clock() - wall_start > limit) {
      PrintfInto(r.message, "wall-clock limit of %.6g s exceeded at simulated t = %.6g s", limit, t);
      End(RunStatus::kWallTimeout, j);
      return true;
    }
    return false;
  }

  RunResult Finish() {
    if (finished) return result;
    RunResult& out_r = r;
    out_r.status = status();
    out_r.sim_time = static_cast<double>(k) * dt;
    // The last state is always in the telemetry, unless it is not finite.
    if (!recorded_last && k > 0 && !Record(out_r.sim_time)) out_r.status = RunStatus::kDiverged;
    metrics.Finish(s, meas, out_r.sim_time, out_r);
    const char* note = ctrl->mission_note();  // a change the controller made to the mission
    if (note != nullptr && note[0] != '\0') {
      if (!out_r.message.empty()) out_r.message += "; ";
      out_r.message += note;
    }
    sim_internal::FillFaultSummary(m.params.drives, ctrl, metrics.roll_degraded_max_abs(), out_r);
    sim_internal::DropNonFiniteMetrics(out_r);
    sim_internal::CheckCriteria(m.params.criteria, out_r);
    out_r.wall_time = 0.0;
    ended = true;  // status() keeps the final status
    finished = true;
    result = out_r;
    return result;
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
  SensorData drive_in{};                       // scratch: what the controller samples next
  NavSamples samples{};
  ActuatorCommand cmd{};
  sim_internal::MetricsAccumulator metrics;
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
    throw std::invalid_argument(
        "Simulation: ControlLevel::kCustom needs the caller's Controller (the other constructor)");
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
    throw std::logic_error("Simulation::SetDriveCommand: the control level is '" + std::string(ToString(impl_->level)) +
                           "', not 'drive'");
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

#pragma once
/// A simulation you step yourself: the closed loop of RunScenario (sensor suite, navigation filter,
/// controller at its vehicle and servo rates, plant steps, metrics, telemetry, status checks), one
/// vehicle-controller period per Step(). RunScenario is a loop over this class, so stepping it to
/// its end gives bitwise the same telemetry rows, metrics, status and counters (docs/simulation.md).
///
/// Usage:
///   const ScenarioModel m = ScenarioModel::Build(params);
///   Simulation sim(m, &sink);                // writes the row at t = 0
///   while (!sim.done()) sim.Step();          // one vehicle period each
///   const RunResult r = sim.Finish();        // last row, metrics, criteria
///
/// It lives in its own header (not simulation.hpp, which RunScenario's callers include) because
/// it needs the whole ScenarioModel; both are defined in simulation.cpp.
///
/// The controller in the loop is the scenario's own (SWAN's, made by MakeController) unless the
/// caller chooses another level (ControlLevel): vehicle-level or drive-level set-points given
/// between steps (SetVehicleCommand, SetDriveCommand), or a whole Controller of the caller's.
#include <functional>
#include <memory>
#include <string>

#include "swan/common/signals.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/external_control.hpp"
#include "swan/plant/plant.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/sim/telemetry.hpp"

namespace swan {

/// Who controls the plant in a Simulation.
enum class ControlLevel {
  kScenario,  ///< the scenario's controller (SWAN's mission controller, or its open-loop schedule)
  kVehicle,   ///< the caller's thrust direction, propeller speed and duct set-points (SetVehicleCommand)
  kDrive,     ///< the caller's three motor voltages and propeller speed (SetDriveCommand)
  kCustom,    ///< a Controller object of the caller's, given to the constructor
};
std::string_view ToString(ControlLevel level);

/// What one Step() ended with.
struct StepResult {
  RunStatus status{RunStatus::kTimeUp};  ///< as Simulation::status()
  bool done{false};                      ///< the run has ended (Step() does nothing more)
  double time{0.0};                      ///< simulated time reached [s]
};

/// The closed loop of one scenario, stepped by the caller. Keeps a REFERENCE to the model: the
/// ScenarioModel must outlive the Simulation (and must not change while it lives). Move-only.
///
/// Clock: one Step() advances one vehicle-controller period, `vehicle_every` plant steps of
/// numerics.dt (fewer in the last period if the duration is not a whole number of periods, and
/// fewer when the run ends inside the period). Inside the period the servo loop ticks every
/// `servo_every` plant steps and telemetry rows go to the sink every `record_every` plant steps,
/// as in RunScenario.
///
/// Step() never allocates and never throws (unless the sink or a watch callback does); a run that
/// goes wrong ends with its status (kDiverged, kFkFailed, kMissionFailed) and message. The
/// constructor, Reset and Finish allocate.
class Simulation {
 public:
  /// Builds the controller, the sensor suite and (when sensors are modelled) the navigation filter
  /// and writes the telemetry row at t = 0 to `sink` (may be null; must outlive the Simulation or
  /// be replaced by set_sink).
  ///
  /// `level` kVehicle and kDrive start from the zero command (thrust along the hull, n* = 0,
  /// zero voltages); kCustom is refused here (std::invalid_argument: use the constructor below).
  /// Under kVehicle, kDrive and kCustom the mission never reports completion or failure (the
  /// caller's controller decides); the run ends at the duration, or on a terminal status
  /// (diverged, fk_failed), and the scenario's metrics and criteria are computed as usual.
  explicit Simulation(const ScenarioModel& m, TelemetrySink* sink = nullptr,
                      ControlLevel level = ControlLevel::kScenario);
  /// The caller's own controller in the loop (kCustom), ticked as SWAN's is: Start at t = 0 and
  /// at every Reset, TickVehicle at each vehicle period, TickServo at each servo tick, on the
  /// SensorData the scenario's sensors and navigation give. Throws std::invalid_argument if null.
  Simulation(const ScenarioModel& m, std::unique_ptr<Controller> controller, TelemetrySink* sink = nullptr);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Starts the run again from t = 0 with the scenario's own seeds: the same model gives bitwise
  /// the same run again. Writes the row at t = 0 to the current sink. Keeps the watch.
  void Reset();
  /// The same with `sensor_seed` in place of `sensors.seed` (every sensor random sequence: noise,
  /// bias walks, dropouts, outliers, encoder noise). The environment's current variation keeps
  /// `environment.seed` of the scenario (its random state is made by the plant from the model;
  /// build another ScenarioModel to change it). With the ideal profile nothing is random in the
  /// sensors, so the run does not change. Throws std::invalid_argument for a negative seed.
  void Reset(int sensor_seed);

  /// kVehicle: the set-point from the next vehicle tick on (the start of the next Step). Throws
  /// std::invalid_argument with the reason when the command is not finite or out of range (the
  /// wrist's tilt limit, n* within what speed.thrust_max and reverse_ratio give with the
  /// controller's propeller model, |σ̇*| ≤ duct_rate_max); the command in force then stays.
  /// Throws std::logic_error under another level.
  void SetVehicleCommand(const VehicleCommand& c);
  /// kDrive: the voltages and n* from the next servo tick on. Throws std::invalid_argument when a
  /// value is not finite or out of range (|u_i| ≤ controller.tvc.servo.u_max, n* as above),
  /// std::logic_error under another level.
  void SetDriveCommand(const ActuatorCommand& c);
  ControlLevel control_level() const;
  /// The ranges SetVehicleCommand and SetDriveCommand accept (from the scenario's controller).
  const CommandLimits& command_limits() const;

  /// Advances one vehicle-controller period (the vehicle tick at its start, then its servo ticks
  /// and plant steps), stopping early when the run ends. After the end it does nothing and returns
  /// the same result again.
  StepResult Step();
  /// Advances round(seconds / vehicle period) periods (none for seconds ≤ half a period), or
  /// fewer when the run ends. Lands on the vehicle-period grid.
  StepResult StepFor(double seconds);

  /// Ends the run where it is: writes the last row if it is not in the telemetry yet, computes
  /// the metrics and checks the scenario's criteria, as RunScenario returns them (wall_time 0:
  /// the caller owns the clock). A second call returns the same result and writes nothing.
  /// Finishing before done() is allowed: the run ends as if the duration ended here.
  RunResult Finish();

  /// Every 1024 plant steps (counted from t = 0, inside Step) calls `progress` with the fraction
  /// of the duration done, then, when `clock` is given, ends the run with kWallTimeout if
  /// clock() − wall_start exceeds simulation.wall_time_limit. Empty functions switch either off
  /// (the default: a Simulation you step has no wall-clock limit). RunScenario uses this.
  void Watch(ProgressFn progress, WallClockFn clock, double wall_start);
  /// Rows from now on go to `sink` (may be null).
  void set_sink(TelemetrySink* sink);

  bool done() const;
  double time() const;  ///< simulated time [s], a whole number of plant steps
  /// kDiverged, kFkFailed, kMissionFailed or kWallTimeout once the run ended on one; otherwise
  /// the status Finish() would give now: kCompleted once the mission reported completion, else
  /// kTimeUp (also while the run is going on).
  RunStatus status() const;
  const std::string& message() const;  ///< detail of a terminal status; empty otherwise

  const ScenarioModel& model() const;
  const PlantState& state() const;      ///< the true plant state
  const PlantScratch& scratch() const;  ///< what the plant carries between steps (wrist pose, ...)
  const PlantOutputs& outputs() const;  ///< the plant's outputs of the last step (thrust, current, ...)
  const SensorData& truth() const;      ///< the true state as measured quantities (telemetry, metrics)
  /// What the controller sees: the drives' sensors (encoder noise and quantisation, at servo
  /// samples) and the navigation solution (the filter's, or the truth with the ideal profile).
  const SensorData& sensors() const;
  const NavigationState& estimate() const;  ///< the navigation solution part of sensors()
  const NavSamples& last_samples() const;   ///< sensor samples delivered at the last vehicle tick
  const ControlTelemetry& control() const;  ///< the controller's references and internals
  const ActuatorCommand& command() const;   ///< the actuator command in force
  long plant_steps() const;
  long servo_ticks() const;
  long vehicle_ticks() const;
  long rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swan

#pragma once
/// What a run ends with (status, message, counters, metrics, fault block) and RunScenario, the
/// whole closed loop in one call: a multi-rate scheduler that ticks a Controller at its vehicle
/// and servo rates, advances the plant in fixed steps, records telemetry and computes metrics
/// (docs/code.md §1). Both are defined in simulation.cpp, with the Simulation of step.hpp.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "swan/control/controller.hpp"
#include "swan/sim/metrics.hpp"
#include "swan/sim/telemetry.hpp"

namespace swan {

enum class RunStatus {
  kCompleted,            ///< the mission reported completion
  kTimeUp,               ///< the simulated duration ran out (normal end of an open-loop run)
  kMissionFailed,        ///< the controller reported a failed mission
  kDiverged,             ///< non-finite or exploding plant state; telemetry kept up to that point
  kFkFailed,             ///< the wrist forward kinematics lost the working mode
  kWallTimeout,          ///< wall-clock limit exceeded
  kDegradedUnreachable,  ///< a drive failed and the degraded mode cannot reach the target (docs/faults.md)
  kDegradedFailed,       ///< the mission failed while flying in the degraded mode (docs/faults.md)
};
std::string_view ToString(RunStatus s);

/// Drive faults of a run (summary.json "fault" block, docs/telemetry.md): what was injected, what
/// the vehicle's DriveMonitor decided and what the degraded mode had to work with.
struct FaultSummary {
  bool monitored{false};      ///< the controller watched its drives (a VehicleController with fault detection on)
  int injected_drive{0};      ///< drives.fault_motor (0: none injected)
  std::string injected_kind;  ///< stuck, slowed, runaway ("" when none)
  double injected_time{0.0};  ///< [s]
  double injected_torque_scale{1.0};  ///< slowed: fraction of the torque left [-]
  int drive{0};                       ///< drive found faulty, 1..3 (0: none)
  std::string kind;                   ///< stuck, runaway, weak ("" when none)
  double time{0.0};                   ///< when it was decided [s]
  double torque_ratio{1.0};           ///< weak: the estimated fraction of torque left [-]
  bool held{false};                   ///< the degraded mode held a drive
  double prop_speed_max{0.0};         ///< degraded: propeller-speed limit of the roll bound [rev/s]
  double speed_max{0.0};              ///< degraded: top speed at that thrust [m/s]
  double roll_bound_deg{0.0};         ///< controller.fault_detection.roll_max_deg
  double held_angle{0.0};             ///< the held joint's angle [rad]
  double tilt_limit_deg{0.0};         ///< the wrist's tilt limit (the axes the mode may ask for) [deg]
  double reach_tilt_min_deg{
      0.0};  ///< degraded reachable set: smallest over azimuths of the largest reachable tilt [deg]
  double reach_tilt_max_deg{0.0};  ///< … largest over azimuths [deg]
  double roll_max_abs_deg{0.0};    ///< max |roll| from the hold to the end [deg]
  double peak_runaway{0.0}, peak_stuck{0.0},
      peak_weak{0.0};  ///< test statistics over their thresholds (DriveMonitorPeaks)
  double peak_runaway_time{0.0}, peak_stuck_time{0.0}, peak_weak_time{0.0};  ///< time beyond them over the persistence
  std::array<double, 3> friction_learned{};  ///< each drive's dry friction as the weak test ended with [N·m]
  double friction_estimate{0.0};             ///< controller.servo.friction_torque, what it started from [N·m]
};

struct RunResult {
  RunStatus status{RunStatus::kTimeUp};
  std::string message;    ///< human-readable detail (where and when it went wrong)
  double sim_time{0.0};   ///< simulated time reached [s]
  double wall_time{0.0};  ///< [s]
  long plant_steps{0};
  long servo_ticks{0};
  long vehicle_ticks{0};
  long rows{0};
  std::vector<Metric> metrics;
  std::vector<std::string> failed_criteria;  ///< criteria of the scenario that were not met
  FaultSummary fault;
};

struct ScenarioModel;  // swan/sim/scenario.hpp

/// Called now and then during a run with the fraction of the duration done (0..1).
using ProgressFn = std::function<void(double)>;

/// A monotonic clock in seconds from an arbitrary origin. RunScenario reads it for the wall-clock
/// limit and RunResult::wall_time; empty means std::chrono::steady_clock. Tests give their own to
/// exercise the limit without depending on the machine's speed.
using WallClockFn = std::function<double()>;

/// Runs the scenario to its end (mission complete, time up, divergence, wall-clock limit).
/// Telemetry rows go to `sink` (may be null). Deterministic: the same model gives bitwise the
/// same rows and metrics (a wall-clock timeout aside, which depends on the clock). A loop over
/// Simulation (swan/sim/step.hpp).
RunResult RunScenario(const ScenarioModel& m, TelemetrySink* sink, const ProgressFn& progress = {},
                      const WallClockFn& wall_clock = {});

}  // namespace swan

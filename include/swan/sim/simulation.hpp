#pragma once
/// The closed loop: a multi-rate scheduler that ticks a Controller at its vehicle and servo rates,
/// advances the plant in fixed steps, records telemetry and computes metrics (DESIGN.md data flow).
#include <cstdint>
#include <string>
#include <vector>

#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/control/controller.hpp"
#include "swan/sim/metrics.hpp"
#include "swan/sim/telemetry.hpp"

namespace swan {

/// Rates and limits of a run (YAML block `simulation`). The plant's own numerics (integrators,
/// motor sub-steps) are visited in the same block by ScenarioParams.
struct SchedulerParams {
  double duration{120.0};         ///< simulated time limit [s]
  double servo_rate{1000.0};      ///< servo loop rate [Hz]; 1/(dt·servo_rate) must be an integer
  double vehicle_rate{100.0};     ///< vehicle loop rate [Hz]; dt must divide its period
  double record_rate{50.0};       ///< telemetry rows per second [Hz]; dt must divide its period
  double wall_time_limit{600.0};  ///< wall-clock limit of one run [s]
  bool stop_when_complete{true};  ///< end the run when the mission reports completion
  double hold_after_complete{0.0};///< keep simulating this long after completion [s]

  template <class V>
  void Visit(V& v) {
    v.Field("duration", duration, {.unit = "s", .bounds = {0.0, 1e6, true, false}, .doc = "simulated time limit of the run", .range_source = "11.6 days of simulated time, beyond any battery AUV's endurance (a day or two); positive, since a run must take a step"});
    v.Field("servo_rate", servo_rate, {.unit = "Hz", .bounds = {1.0, 1e6}, .doc = "servo loop rate; the plant step dt must divide the servo period", .range_source = "from 1 Hz to 1 MHz; the plant step must divide the servo period, so the upper end only matters with dt of 1 µs"});
    v.Field("vehicle_rate", vehicle_rate, {.unit = "Hz", .bounds = {0.1, 1e6}, .doc = "guidance/attitude/duct loop rate; dt must divide its period", .range_source = "from one update in 10 s to 1 MHz; the plant step must divide its period, so the upper end only matters with dt of 1 µs"});
    v.Field("record_rate", record_rate, {.unit = "Hz", .bounds = {0.01, 1e6}, .doc = "telemetry rows per second; dt must divide its period", .range_source = "from one row in 100 s to 1 MHz; the plant step must divide its period"});
    v.Field("wall_time_limit", wall_time_limit, {.unit = "s", .bounds = {0.0, 1e7, true, false}, .doc = "wall-clock limit of one run; exceeding it ends the run with status timeout", .range_source = "116 days of wall clock, beyond any batch job; positive, since 0 would stop every run at once"});
    v.Field("stop_when_complete", stop_when_complete, {.doc = "end the run when the mission reports completion"});
    v.Field("hold_after_complete", hold_after_complete, {.unit = "s", .bounds = ranges::Time(true), .doc = "simulated time kept after completion before stopping"});
  }
};

enum class RunStatus {
  kCompleted,     ///< the mission reported completion
  kTimeUp,        ///< the simulated duration ran out (normal end of an open-loop run)
  kMissionFailed, ///< the controller reported a failed mission
  kDiverged,      ///< non-finite or exploding plant state; telemetry kept up to that point
  kFkFailed,      ///< the wrist forward kinematics lost the working mode
  kWallTimeout,   ///< wall-clock limit exceeded
  kDegradedUnreachable,  ///< a drive failed and the degraded mode cannot reach the target (docs/faults.md)
};
std::string_view ToString(RunStatus s);

/// Drive faults of a run (summary.json "fault" block, docs/telemetry.md): what was injected, what
/// the vehicle's DriveMonitor decided and what the degraded mode had to work with.
struct FaultSummary {
  bool monitored{false};        ///< the controller watched its drives (a VehicleController with fault detection on)
  int injected_drive{0};        ///< drives.fault_motor (0: none injected)
  std::string injected_kind;    ///< stuck, slowed, runaway ("" when none)
  double injected_time{0.0};    ///< [s]
  double injected_torque_scale{1.0};  ///< slowed: fraction of the torque left [-]
  int drive{0};                 ///< drive found faulty, 1..3 (0: none)
  std::string kind;             ///< stuck, runaway, weak ("" when none)
  double time{0.0};             ///< when it was decided [s]
  double torque_ratio{1.0};     ///< weak: the estimated fraction of torque left [-]
  bool held{false};             ///< the degraded mode held a drive
  double prop_speed_max{0.0};   ///< degraded: propeller-speed limit of the roll bound [rev/s]
  double speed_max{0.0};        ///< degraded: top speed at that thrust [m/s]
  double roll_bound_deg{0.0};   ///< controller.fault_detection.roll_max_deg
  double held_angle{0.0};       ///< the held joint's angle [rad]
  double tilt_limit_deg{0.0};   ///< the wrist's tilt limit (the axes the mode may ask for) [deg]
  double reach_tilt_min_deg{0.0};  ///< degraded reachable set: smallest over azimuths of the largest reachable tilt [deg]
  double reach_tilt_max_deg{0.0};  ///< … largest over azimuths [deg]
  double roll_max_abs_deg{0.0};    ///< max |roll| from the hold to the end [deg]
  double peak_runaway{0.0}, peak_stuck{0.0}, peak_weak{0.0};  ///< test statistics over their thresholds (DriveMonitorPeaks)
  double peak_runaway_time{0.0}, peak_stuck_time{0.0}, peak_weak_time{0.0};  ///< time beyond them over the persistence
};

struct RunResult {
  RunStatus status{RunStatus::kTimeUp};
  std::string message;         ///< human-readable detail (where and when it went wrong)
  double sim_time{0.0};        ///< simulated time reached [s]
  double wall_time{0.0};       ///< [s]
  long plant_steps{0};
  long servo_ticks{0};
  long vehicle_ticks{0};
  long rows{0};
  std::vector<Metric> metrics;
  std::vector<std::string> failed_criteria;  ///< criteria of the scenario that were not met
  FaultSummary fault;
};

}  // namespace swan

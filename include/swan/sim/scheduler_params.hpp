#pragma once
/// Rates and limits of a run: the scheduler part of the YAML block `simulation` (ScenarioParams).
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"

namespace swan {

/// Rates and limits of a run (YAML block `simulation`). The plant's own numerics (integrators,
/// motor sub-steps) are visited in the same block by ScenarioParams.
struct SchedulerParams {
  double duration{120.0};           ///< simulated time limit [s]
  double servo_rate{1000.0};        ///< servo loop rate [Hz]; 1/(dt·servo_rate) must be an integer
  double vehicle_rate{100.0};       ///< vehicle loop rate [Hz]; dt must divide its period
  double record_rate{50.0};         ///< telemetry rows per second [Hz]; dt must divide its period
  double wall_time_limit{600.0};    ///< wall-clock limit of one run [s]
  bool stop_when_complete{true};    ///< end the run when the mission reports completion
  double hold_after_complete{0.0};  ///< keep simulating this long after completion [s]

  template <class V>
  void Visit(V& v) {
    v.Field("duration", duration,
            {.unit = "s",
             .bounds = {0.0, 1e6, true, false},
             .doc = "simulated time limit of the run",
             .range_source = "11.6 days of simulated time, beyond any battery AUV's endurance (a day or two); "
                             "positive, since a run must take a step"});
    v.Field("servo_rate", servo_rate,
            {.unit = "Hz",
             .bounds = {1.0, 1e6},
             .doc = "servo loop rate; the plant step dt must divide the servo period",
             .range_source = "from 1 Hz to 1 MHz; the plant step must divide the servo period, so the upper end only "
                             "matters with dt of 1 µs"});
    v.Field("vehicle_rate", vehicle_rate,
            {.unit = "Hz",
             .bounds = {0.1, 1e6},
             .doc = "guidance/attitude/duct loop rate; dt must divide its period",
             .range_source = "from one update in 10 s to 1 MHz; the plant step must divide its period, so the upper "
                             "end only matters with dt of 1 µs"});
    v.Field("record_rate", record_rate,
            {.unit = "Hz",
             .bounds = {0.01, 1e6},
             .doc = "telemetry rows per second; dt must divide its period",
             .range_source = "from one row in 100 s to 1 MHz; the plant step must divide its period"});
    v.Field("wall_time_limit", wall_time_limit,
            {.unit = "s",
             .bounds = {0.0, 1e7, true, false},
             .doc = "wall-clock limit of one run; exceeding it ends the run with status timeout",
             .range_source =
                 "116 days of wall clock, beyond any batch job; positive, since 0 would stop every run at once"});
    v.Field("stop_when_complete", stop_when_complete, {.doc = "end the run when the mission reports completion"});
    v.Field("hold_after_complete", hold_after_complete,
            {.unit = "s", .bounds = ranges::Time(true), .doc = "simulated time kept after completion before stopping"});
  }
};

}  // namespace swan

#pragma once
/// Mission metrics computed during the run (never from stored telemetry), and the pass/fail
/// criteria a scenario may set on them.
#include <array>
#include <string_view>

#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// Time windows for the metrics (YAML block `metrics`).
struct MetricsParams {
  double axis_error_start{1.0};     ///< thrust-axis error statistics start here [s]
  double roll_steady_window{10.0};  ///< steady roll = statistics over the last window [s]
  double roll_peak_start{0.0};      ///< window for the peak |roll| (e.g. around a thrust step) [s]
  double roll_peak_end{1e9};        ///< [s]
  double cross_track_start{0.0};    ///< cross-track statistics start here [s]

  template <class V>
  void Visit(V& v) {
    v.Field("axis_error_start", axis_error_start,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "start of the thrust-axis error statistics (e.g. after the first period of a sine)"});
    v.Field(
        "roll_steady_window", roll_steady_window,
        {.unit = "s", .bounds = ranges::Time(false), .doc = "steady roll is taken over the last window of the run"});
    v.Field("roll_peak_start", roll_peak_start,
            {.unit = "s", .bounds = ranges::Time(true), .doc = "start of the window for the peak |roll|"});
    v.Field("roll_peak_end", roll_peak_end,
            {.unit = "s", .bounds = ranges::Time(true), .doc = "end of the window for the peak |roll|"});
    v.Field("cross_track_start", cross_track_start,
            {.unit = "s", .bounds = ranges::Time(true), .doc = "start of the cross-track statistics"});
  }
};

/// Optional pass/fail thresholds (YAML block `criteria`); 0 means "not checked".
struct CriteriaParams {
  double axis_error_max_deg{0.0};
  double roll_steady_max_abs_deg{0.0};
  double dock_position_error_m{0.0};
  double dock_final_speed_mps{0.0};
  double dock_heading_error_deg{0.0};
  double cross_track_max_m{0.0};

  template <class V>
  void Visit(V& v) {
    v.Field("axis_error_max_deg", axis_error_max_deg,
            {.unit = "deg",
             .bounds = ranges::CriterionAngle(),
             .doc = "fail if the max thrust-axis error exceeds this (0: not checked)"});
    v.Field("roll_steady_max_abs_deg", roll_steady_max_abs_deg,
            {.unit = "deg",
             .bounds = ranges::CriterionAngle(),
             .doc = "fail if the steady |roll| exceeds this (0: not checked)"});
    v.Field("dock_position_error_m", dock_position_error_m,
            {.unit = "m",
             .bounds = ranges::Length(true),
             .doc = "fail if the final distance to the docking point exceeds this (0: not checked)"});
    v.Field(
        "dock_final_speed_mps", dock_final_speed_mps,
        {.unit = "m/s", .bounds = ranges::Speed(true), .doc = "fail if the final speed exceeds this (0: not checked)"});
    v.Field("dock_heading_error_deg", dock_heading_error_deg,
            {.unit = "deg",
             .bounds = ranges::CriterionAngle(),
             .doc = "fail if the final heading error exceeds this (0: not checked)"});
    v.Field("cross_track_max_m", cross_track_max_m,
            {.unit = "m",
             .bounds = ranges::Length(true),
             .doc = "fail if the max path deviation exceeds this (0: not checked)"});
  }
};

/// One named metric value.
struct Metric {
  std::string_view name;
  double value{0.0};
  std::string_view unit;
};

/// Running statistics of one signal: max |x|, RMS, mean, sample count.
struct RunningStats {
  double max_abs{0.0};
  double sum{0.0};
  double sum_sq{0.0};
  long count{0};
  void Add(double x);
  double rms() const;
  double mean() const;
};

}  // namespace swan

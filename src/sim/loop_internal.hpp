#pragma once
/// Pieces of the closed loop of simulation.cpp that are not the loop itself: the statistics a run
/// gathers (run_metrics.cpp), its telemetry row (telemetry_row.cpp) and what Finish adds to the
/// result, criteria and the fault block (run_summary.cpp).
#include "swan/control/controller.hpp"
#include "swan/plant/plant.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/sim/telemetry.hpp"

namespace swan::sim_internal {

/// Statistics gathered during the run.
class MetricsAccumulator {
 public:
  /// `estimated`: the controllers fly on the filter's estimate, so its error is accumulated (with
  /// the truth as the navigation solution the nav_* metrics are 0 and nothing is computed).
  MetricsAccumulator(const ScenarioParams& p, double duration, bool estimated)
      : p_(&p), steady_start_(duration - p.metrics.roll_steady_window), estimated_(estimated) {}

  void Update(double t, double dt, const PlantState& s, const PlantOutputs& out, const SensorData& meas,
              const NavigationState& nav, const ControlTelemetry& c, double axis_error);
  double roll_degraded_max_abs() const { return roll_degraded_.max_abs; }

  /// Appends the metrics of the run to r.metrics.
  void Finish(const PlantState& s, const SensorData& meas, double t_end, RunResult& r) const;

 private:
  struct DockSample {
    double position{0.0};  // |p − P0| [m]
    double speed{0.0};     // |v| [m/s]
    double heading{0.0};   // |φ − φ0| (constrained docking only) [deg]
  };
  DockSample DockErrors(const PlantState& s, const SensorData& meas) const;
  void UpdateDock(double t, const PlantState& s, const SensorData& meas, const ControlTelemetry& c);
  void FinishDock(const PlantState& s, const SensorData& meas, double t_end, RunResult& r) const;

  bool was_holding_{false};
  double arrival_time_{-1.0};
  double hold_end_{0.0};  // last sample of the last hold window [s]
  int arrivals_{0};
  DockSample arrival_{};
  DockSample hold_worst_{};
  ControlTelemetry dock_last_{};  // the controller's latest docking prediction and release (math.md §6.8)

  const ScenarioParams* p_;  // a pointer, so a reset can assign a fresh accumulator
  double steady_start_;
  bool estimated_;
  RunningStats axis_error_, roll_all_, roll_steady_, roll_peak_, cross_track_, thrust_, roll_degraded_;
  RunningStats nav_position_, nav_velocity_, nav_heading_, nav_tilt_, nav_current_;
  double path_length_{0.0};
};

/// The telemetry row of time t (docs/telemetry.md).
void FillRow(const PlantModel& pm, double t, const PlantState& s, const PlantScratch& w, const PlantOutputs& out,
             const SensorData& meas, const NavigationState& nav, const ControlTelemetry& c, const ActuatorCommand& cmd,
             double axis_error, TelemetryRow& row);

/// Drops every metric that is not finite and names it in r.message; such a run is diverged
/// (summary.json never holds null).
void DropNonFiniteMetrics(RunResult& r);

/// Appends to r.failed_criteria each criterion of `criteria` its metric does not meet (a limit of
/// 0 is not checked).
void CheckCriteria(const CriteriaParams& criteria, RunResult& r);

/// The fault block of the summary, and the false-alarm statistics as metrics (sweeps read them).
/// `law`: the controller of the run; `roll_degraded_max_abs`: MetricsAccumulator's [deg].
void FillFaultSummary(const DriveParams& drives, const Controller* law, double roll_degraded_max_abs, RunResult& r);

}  // namespace swan::sim_internal

#include "swan/sim/scenario.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/control/open_loop.hpp"
#include "swan/control/vehicle_controller.hpp"

namespace swan {
namespace {

/// Plant steps per period of `rate`; records a violation when the period is not a whole number
/// of plant steps.
long StepsPerPeriod(double rate, double dt, const char* key, std::vector<Violation>& out) {
  const double ratio = 1.0 / (rate * dt);
  const long n = std::lround(ratio);
  if (n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-9 * ratio) {
    out.push_back({key, FormatNumber(rate),
                   "1/(rate * simulation.dt) must be a whole number >= 1 (dt = " + FormatNumber(dt) + " s gives " +
                       FormatNumber(ratio) + ")"});
    return 1;
  }
  return n;
}

}  // namespace

ScenarioModel ScenarioModel::Build(const ScenarioParams& p, const std::string& file) {
  std::vector<Violation> violations;
  ScenarioModel m;
  m.params = p;

  m.wrist = WristModel::Build(p.wrist, violations, "wrist");
  if (violations.empty()) {  // the plant is built on a valid wrist only
    m.plant = PlantModel::Build(p.vehicle, p.propeller, p.duct, p.drives, p.environment, p.simulation.numerics, m.wrist,
                                violations);
  }

  CheckSensorParams(p.sensors, p.simulation.scheduler.vehicle_rate, violations);
  CheckNavParams(p.navigation, violations);

  const SchedulerParams& sc = p.simulation.scheduler;
  const double dt = p.simulation.numerics.dt;
  m.servo_every = StepsPerPeriod(sc.servo_rate, dt, "simulation.servo_rate", violations);
  m.vehicle_every = StepsPerPeriod(sc.vehicle_rate, dt, "simulation.vehicle_rate", violations);
  m.record_every = StepsPerPeriod(sc.record_rate, dt, "simulation.record_rate", violations);
  if (m.vehicle_every % m.servo_every != 0) {
    violations.push_back({"simulation.vehicle_rate", FormatNumber(sc.vehicle_rate),
                          "the vehicle period must be a whole number of servo periods"});
  }
  m.total_steps = std::lround(sc.duration / dt);
  if (m.total_steps < 1) {
    violations.push_back(
        {"simulation.duration", FormatNumber(sc.duration), "must be at least one plant step (simulation.dt)"});
  }
  if (p.metrics.roll_peak_end < p.metrics.roll_peak_start) {
    violations.push_back({"metrics.roll_peak_end", FormatNumber(p.metrics.roll_peak_end),
                          ">= metrics.roll_peak_start (" + FormatNumber(p.metrics.roll_peak_start) + " s)"});
  }
  const DockParams& dock = p.mission.dock;
  if (p.mission.type == MissionType::kDock && !dock.constrained &&
      dock.final_heading_policy != FinalHeadingPolicy::kExact) {
    violations.push_back({"mission.dock.final_heading_policy",
                          dock.final_heading_policy == FinalHeadingPolicy::kIntoCurrent ? "into_current" : "attempt",
                          "applies to a preset final heading only (mission.dock.constrained: true); a free-heading "
                          "docking already ends heading into the current"});
  }
  if (p.mission.type != MissionType::kOpenLoop) {
    // Planning-time check of the mission from the actual start point (infeasible docking plans,
    // climbs steeper than the speed allows).
    const ControlParams& c = p.controller;
    const PlanReport plan = CheckMission(c.attitude, c.speed, c.guidance, p.mission, c.vehicle_model, p.initial.p_0G);
    if (!plan.message.empty() && plan.status != PlanStatus::kOk) {
      violations.push_back({plan.key, "", plan.message});
    }
  }
  if (!violations.empty()) throw ConfigError(file, std::move(violations));
  return m;
}

std::unique_ptr<Controller> MakeController(const ScenarioModel& m) {
  return MakeMissionController(m.wrist, m.params.controller, m.params.mission);
}

}  // namespace swan

// What Simulation::Finish adds to the result besides the metrics: the check of the non-finite
// ones, the scenario's criteria and the fault block of summary.json (docs/telemetry.md).
#include <cmath>
#include <string>
#include <string_view>

#include "sim/loop_internal.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/error.hpp"
#include "swan/control/vehicle_controller.hpp"

namespace swan::sim_internal {
namespace {

/// A visitor of CriteriaParams: each field is the limit of the metric of the same name.
struct CriteriaCheck {
  RunResult* r;

  void Field(std::string_view metric, double& limit, const FieldInfo& /*info*/) const {
    if (limit <= 0.0) return;  // not checked
    for (const Metric& x : r->metrics) {
      if (x.name == metric && !(std::abs(x.value) <= limit)) {
        r->failed_criteria.push_back(std::string(metric) + " = " + FormatNumber(x.value) + " exceeds " +
                                     FormatNumber(limit));
      }
    }
  }
};

}  // namespace

void DropNonFiniteMetrics(RunResult& r) {
  for (auto it = r.metrics.begin(); it != r.metrics.end();) {
    if (std::isfinite(it->value)) {
      ++it;
      continue;
    }
    r.status = RunStatus::kDiverged;
    if (!r.message.empty()) r.message += "; ";
    r.message += "metric " + std::string(it->name) + " is not finite";
    it = r.metrics.erase(it);
  }
}

void CheckCriteria(const CriteriaParams& criteria, RunResult& r) {
  CriteriaParams limits = criteria;  // Visit takes its fields by reference
  CriteriaCheck check{&r};
  limits.Visit(check);
}

void FillFaultSummary(const DriveParams& drives, const Controller* law, double roll_degraded_max_abs,
                      RunResult& out_r) {
  FaultSummary& f = out_r.fault;
  f = FaultSummary{};
  if (drives.fault_motor > 0) {
    f.injected_drive = drives.fault_motor;
    for (const auto& e : kDriveFaultNames)
      if (e.value == drives.fault_kind) f.injected_kind = std::string(e.name);
    f.injected_time = drives.fault_time;
    f.injected_torque_scale = drives.fault_kind == DriveFault::kSlowed ? drives.fault_torque_scale : 0.0;
  }
  const auto* vc = dynamic_cast<const VehicleController*>(law);
  if (vc == nullptr || !vc->drive_monitor().params().enabled) return;
  f.monitored = true;
  const DriveMonitor& mon = vc->drive_monitor();
  const DriveDiagnosis& d = mon.diagnosis();
  if (d.kind != DriveFaultClass::kNone) {
    f.drive = d.drive + 1;
    for (const auto& e : kDriveFaultClassNames)
      if (e.value == d.kind) f.kind = std::string(e.name);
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
    f.roll_max_abs_deg = roll_degraded_max_abs;
  }
  f.peak_runaway = mon.peaks().runaway;
  f.peak_stuck = mon.peaks().stuck;
  f.peak_weak = mon.peaks().weak;
  f.peak_runaway_time = mon.peaks().runaway_time;
  f.peak_stuck_time = mon.peaks().stuck_time;
  f.peak_weak_time = mon.peaks().weak_time;
  const Vec3 friction = mon.learned_friction();
  f.friction_learned = {friction[0], friction[1], friction[2]};
  f.friction_estimate = mon.friction_estimate();
  out_r.metrics.push_back({"fault_detected", d.kind == DriveFaultClass::kNone ? 0.0 : 1.0, ""});
  out_r.metrics.push_back({"fault_peak_runaway", f.peak_runaway, ""});
  out_r.metrics.push_back({"fault_peak_stuck", f.peak_stuck, ""});
  out_r.metrics.push_back({"fault_peak_weak", f.peak_weak, ""});
  out_r.metrics.push_back({"fault_peak_runaway_time", f.peak_runaway_time, ""});
  out_r.metrics.push_back({"fault_peak_stuck_time", f.peak_stuck_time, ""});
  out_r.metrics.push_back({"fault_peak_weak_time", f.peak_weak_time, ""});
  if (f.held) out_r.metrics.push_back({"fault_roll_max_abs_deg", f.roll_max_abs_deg, "deg"});
}

}  // namespace swan::sim_internal

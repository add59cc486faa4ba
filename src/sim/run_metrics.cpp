// The statistics of a run (docs/telemetry.md, "summary.json"): sampled at the servo rate, reduced
// to metrics when the run finishes.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "sim/loop_internal.hpp"
#include "swan/common/angles.hpp"

namespace swan::sim_internal {

void MetricsAccumulator::Update(double t, double dt, const PlantState& s, const PlantOutputs& out,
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
  if (p_->mission.type == MissionType::kDock) UpdateDock(t, s, meas, c);
  path_length_ += (s.q_0b * s.v_b).norm() * dt;
  thrust_.Add(out.thrust);
  if (c.fault_class == 1 || c.fault_class == 2) roll_degraded_.Add(roll_deg);
}

void MetricsAccumulator::Finish(const PlantState& s, const SensorData& meas, double t_end, RunResult& r) const {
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
  if (mp.type == MissionType::kDock) FinishDock(s, meas, t_end, r);
  if (mp.type == MissionType::kPath || mp.type == MissionType::kWaypoints) {
    add("cross_track_max_m", cross_track_.max_abs, "m");
    add("cross_track_rms_m", cross_track_.rms(), "m");
  }
  // The navigation solution's errors (all 0 when it was the truth).
  auto rms_and_max = [&add](std::string_view rms, std::string_view max, const RunningStats& x, std::string_view unit) {
    add(rms, x.rms(), unit);
    add(max, x.max_abs, unit);
  };
  rms_and_max("nav_position_error_rms_m", "nav_position_error_max_m", nav_position_, "m");
  rms_and_max("nav_velocity_error_rms_mps", "nav_velocity_error_max_mps", nav_velocity_, "m/s");
  rms_and_max("nav_heading_error_rms_deg", "nav_heading_error_max_deg", nav_heading_, "deg");
  add("nav_tilt_error_max_deg", nav_tilt_.max_abs, "deg");
  rms_and_max("nav_current_error_rms_mps", "nav_current_error_max_mps", nav_current_, "m/s");
}

void MetricsAccumulator::FinishDock(const PlantState& s, const SensorData& meas, double t_end, RunResult& r) const {
  auto add = [&r](std::string_view name, double value, std::string_view unit) {
    r.metrics.push_back({name, value, unit});
  };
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
  add("dock_hold_prediction", dock_last_.dock_hold_prediction, "");
  add("dock_cross_current_mps", dock_last_.dock_cross_current, "m/s");
  add("dock_cross_limit_mps", dock_last_.dock_cross_limit, "m/s");
  add("dock_heading_released", dock_last_.dock_heading_released ? 1.0 : 0.0, "");
}

MetricsAccumulator::DockSample MetricsAccumulator::DockErrors(const PlantState& s, const SensorData& meas) const {
  const DockParams& d = p_->mission.dock;
  // A final heading given up to the current (final_heading_policy into_current) is free from then on.
  const bool constrained = d.constrained && !dock_last_.dock_heading_released;
  return {(s.p_0G - d.target).norm(), s.v_b.norm(),
          constrained ? std::abs(RadToDeg(WrapPi(meas.heading - d.final_heading))) : 0.0};
}

void MetricsAccumulator::UpdateDock(double t, const PlantState& s, const SensorData& meas, const ControlTelemetry& c) {
  dock_last_.dock_hold_prediction = c.dock_hold_prediction;
  dock_last_.dock_cross_current = c.dock_cross_current;
  dock_last_.dock_cross_limit = c.dock_cross_limit;
  dock_last_.dock_heading_released = c.dock_heading_released;
  if (!c.holding) {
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

}  // namespace swan::sim_internal

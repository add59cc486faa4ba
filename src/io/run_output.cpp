#include "swan/io/run_output.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swan/io/output.hpp"
#include "swan/io/scenario_io.hpp"

namespace swan {

void CsvTelemetrySink::Write(const TelemetryRow& row) { w_.WriteRow(row); }

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw IoError("cannot write " + path.string());
}

bool RunSucceeded(const RunResult& r) {
  const bool status_ok = r.status == RunStatus::kCompleted || r.status == RunStatus::kTimeUp;
  return status_ok && r.failed_criteria.empty();
}

std::string SummaryJson(const ScenarioModel& m, const RunResult& r, const std::string& scenario_file) {
  nlohmann::ordered_json j;
  j["scenario"] = m.params.name;
  if (!scenario_file.empty()) j["scenario_file"] = scenario_file;
  j["status"] = std::string(ToString(r.status));
  j["success"] = RunSucceeded(r);
  if (!r.message.empty()) j["message"] = r.message;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (const Metric& x : r.metrics) {
    metrics[std::string(x.name)] = {{"value", x.value}, {"unit", std::string(x.unit)}};
  }
  j["metrics"] = metrics;
  j["failed_criteria"] = r.failed_criteria;
  const FaultSummary& f = r.fault;
  if (f.monitored || f.injected_drive > 0) {
    nlohmann::ordered_json fb;
    fb["monitored"] = f.monitored;
    if (f.injected_drive > 0) {
      fb["injected"] = {{"drive", f.injected_drive}, {"kind", f.injected_kind}, {"time_s", f.injected_time}};
      if (f.injected_kind == "slowed") fb["injected"]["torque_scale"] = f.injected_torque_scale;
    }
    fb["detected"] = f.drive > 0;
    if (f.drive > 0) {
      fb["drive"] = f.drive;
      fb["class"] = f.kind;
      fb["time_s"] = f.time;
      if (f.injected_drive > 0) fb["delay_s"] = f.time - f.injected_time;
      if (f.kind == "weak") fb["torque_ratio"] = f.torque_ratio;
    }
    if (f.held) {
      fb["degraded"] = {{"held_drive", f.drive},
                        {"held_angle_rad", f.held_angle},
                        {"roll_bound_deg", f.roll_bound_deg},
                        {"prop_speed_max_rps", f.prop_speed_max},
                        {"speed_max_mps", f.speed_max},
                        {"tilt_limit_deg", f.tilt_limit_deg},
                        {"reachable_tilt_min_deg", f.reach_tilt_min_deg},
                        {"reachable_tilt_max_deg", f.reach_tilt_max_deg},
                        {"roll_max_abs_deg", f.roll_max_abs_deg}};
    }
    if (f.monitored) {
      fb["peaks"] = {
          {"runaway", f.peak_runaway},           {"stuck", f.peak_stuck},           {"weak", f.peak_weak},
          {"runaway_time", f.peak_runaway_time}, {"stuck_time", f.peak_stuck_time}, {"weak_time", f.peak_weak_time}};
      fb["friction_estimate_Nm"] = f.friction_estimate;
      fb["friction_learned_Nm"] = f.friction_learned;
    }
    j["fault"] = fb;
  }
  j["sim_time_s"] = r.sim_time;
  j["wall_time_s"] = r.wall_time;
  j["real_time_factor"] = r.wall_time > 0.0 ? r.sim_time / r.wall_time : 0.0;
  j["plant_steps"] = r.plant_steps;
  j["servo_ticks"] = r.servo_ticks;
  j["vehicle_ticks"] = r.vehicle_ticks;
  j["telemetry_rows"] = r.rows;
  return j.dump(2) + "\n";
}

RunResult RunToDirectory(const ScenarioModel& m, const std::filesystem::path& dir, const RunOutputOptions& options) {
  const volatile std::sig_atomic_t* interrupt = options.interrupt;
  auto stop_if_interrupted = [interrupt](bool committed) {
    if (interrupt != nullptr && *interrupt != 0) throw RunInterrupted(*interrupt, committed);
  };
  // The exception unwinds the run: the CSV writer closes, OutputDir removes its temporary.
  ProgressFn progress = [&options, &stop_if_interrupted](double f) {
    stop_if_interrupted(false);
    if (options.progress) options.progress(f);
  };
  OutputDir out(dir);
  RunResult r;
  if (m.params.outputs.telemetry) {
    std::vector<std::string> header(kColumnNames.begin(), kColumnNames.end());
    CsvWriter csv(out.PathOf("telemetry.csv"), std::move(header));
    CsvTelemetrySink sink(csv);
    r = RunScenario(m, &sink, progress);
    csv.Close();
  } else {
    r = RunScenario(m, nullptr, progress);
  }
  WriteTextFile(out.PathOf("summary.json"), SummaryJson(m, r, options.scenario_file));
  WriteTextFile(out.PathOf("scenario.resolved.yaml"), WriteResolvedYaml(m.params));
  stop_if_interrupted(false);
  out.Commit();
  stop_if_interrupted(true);
  return r;
}

}  // namespace swan

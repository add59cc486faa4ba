// Controller and recorder kernels: one servo tick and one vehicle tick of the paper's docking
// controller (mid-mission state), and one telemetry row written to CSV.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "swan/io/output.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/telemetry.hpp"

namespace {

/// The docking controller and the sensor data it sees after `seconds` of the mission.
struct MidMission {
  swan::ScenarioModel model;
  std::unique_ptr<swan::Controller> ctrl;
  swan::SensorData meas;
  swan::ActuatorCommand cmd;

  std::vector<swan::SensorData> samples;  ///< the servo samples of the `record` seconds that follow

  explicit MidMission(double seconds, double record = 0.0) {
    const swan::Preset* p = swan::FindPreset("fig8_dock_plus90");
    model = swan::LoadAndBuildScenarioText(std::string(p->yaml), std::string(p->name), {});
    ctrl = swan::MakeController(model);
    swan::PlantState s = swan::MakeInitialState(model.plant, model.params.initial);
    swan::PlantScratch w = swan::MakeScratch(model.plant, s);
    meas = swan::Measure(model.plant, s, w, 0.0);
    ctrl->Start(meas);
    const double dt = model.params.simulation.numerics.dt;
    const long steps = static_cast<long>(seconds / dt), extra = static_cast<long>(record / dt);
    for (long k = 0; k < steps + extra; ++k) {
      if (k % model.vehicle_every == 0) ctrl->TickVehicle(meas);
      if (k % model.servo_every == 0) ctrl->TickServo(meas, cmd);
      (void)swan::StepPlant(model.plant, cmd, s, w);
      meas = swan::Measure(model.plant, s, w, s.t);
      if (k >= steps && (k + 1) % model.servo_every == 0) samples.push_back(meas);
    }
  }
};

// The servo tick on the mission's own successive samples (time, joint angles, roll move as they
// do in flight), from the controller state at the first of them. The vehicle loop is not ticked,
// so the thrust demand stays at its value of t = 28 s. After the last sample the sequence starts
// again one span later in time, so the controller always sees time advance; the joints jump back
// once per 2000 ticks.
void BM_ServoTick(benchmark::State& st) {
  MidMission m(28.0, 2.0);
  MidMission fresh(28.0);  // the controller as it was when the recorded samples began
  m.ctrl = std::move(fresh.ctrl);
  const double span = m.samples.back().t - m.samples.front().t + (m.samples[1].t - m.samples[0].t);
  std::size_t i = 0;
  double shift = 0.0;
  for (auto _ : st) {
    swan::SensorData x = m.samples[i];
    x.t += shift;
    m.ctrl->TickServo(x, m.cmd);
    benchmark::DoNotOptimize(m.cmd);
    if (++i == m.samples.size()) {
      i = 0;
      shift += span;
    }
  }
}
BENCHMARK(BM_ServoTick);

// The same tick called again and again on one sample (dt = 0 after the first): the degenerate
// figure this benchmark reported until session 3, kept for comparison.
void BM_ServoTickRepeatedSample(benchmark::State& st) {
  MidMission m(30.0);
  for (auto _ : st) {
    m.ctrl->TickServo(m.meas, m.cmd);
    benchmark::DoNotOptimize(m.cmd);
  }
}
BENCHMARK(BM_ServoTickRepeatedSample);

void BM_VehicleTick(benchmark::State& st) {
  MidMission m(30.0);
  for (auto _ : st) {
    m.ctrl->TickVehicle(m.meas);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_VehicleTick);

void BM_RecorderRow(benchmark::State& st) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "swan_bench_row.csv";
  std::vector<std::string> header(swan::kColumnNames.begin(), swan::kColumnNames.end());
  swan::TelemetryRow row{};
  for (std::size_t k = 0; k < row.size(); ++k) row[k] = 0.1234567891 * static_cast<double>(k + 1);
  {
    swan::CsvWriter w(path, header);
    for (auto _ : st) {
      row[0] += 0.02;
      w.WriteRow(row);
    }
    w.Close();
  }
  std::filesystem::remove(path);
  st.counters["columns"] = static_cast<double>(row.size());
}
BENCHMARK(BM_RecorderRow);

}  // namespace

BENCHMARK_MAIN();

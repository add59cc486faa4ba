#pragma once
// What the parts of the _swan extension share: the Scenario handle, the telemetry buffer and the
// result dictionary (swan_module.cpp), the binding of swan.Simulation (simulation_binding.cpp),
// that of the wrist functions (wrist_binding.cpp) and the analysis functions (analysis_binding.cpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/sim/telemetry.hpp"

namespace swan::python {

namespace py = pybind11;

inline constexpr std::size_t kCols = static_cast<std::size_t>(Col::kCount);

/// A validated scenario: the built model plus what is needed to load it again with more overrides
/// (the source text, the name used in messages and the overrides already applied).
struct Scenario {
  std::shared_ptr<const ScenarioModel> model;
  std::string text;
  std::string source;  ///< file path, or a name such as "<dict>" for messages
  std::string file;    ///< file path for summary.json ("" when not loaded from a file)
  std::vector<std::string> overrides;
};

/// Collects telemetry rows into one buffer reserved for the whole run (no allocation per row).
class BufferSink final : public TelemetrySink {
 public:
  explicit BufferSink(std::size_t max_rows) { data_.reserve(max_rows * kCols); }
  void Write(const TelemetryRow& row) override { data_.insert(data_.end(), row.begin(), row.end()); }
  std::size_t rows() const { return data_.size() / kCols; }
  const std::vector<double>& data() const { return data_; }
  void clear() { data_.clear(); }

 private:
  std::vector<double> data_;
};

/// Rows a run can write at most: the row at t = 0, one per record period, the final state.
std::size_t MaxRows(const ScenarioModel& m);
/// The rows collected so far as an array of shape (len(COLUMNS), rows), one contiguous column each.
py::array_t<double> TelemetryArray(const BufferSink& sink);
/// What swan.run returns (without the telemetry): status, success, message, times, counters,
/// metrics, failed criteria and the summary.json text.
py::dict ResultDict(const ScenarioModel& m, const RunResult& r, const std::string& file);

/// Registers _swan.Simulation (the step API, swan/sim/step.hpp).
void BindSimulation(py::module_& mod);
/// Registers _swan.WristModel and the vectorised wrist functions (swan/wrist/wrist.hpp).
void BindWrist(py::module_& mod);
/// Registers _swan.linearize, _swan.margins and _swan.tune (python/src/analysis_binding.cpp).
void BindAnalysis(py::module_& mod);

}  // namespace swan::python

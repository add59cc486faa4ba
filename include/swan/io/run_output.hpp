#pragma once
/// Running a scenario into an output directory: telemetry.csv, summary.json and
/// scenario.resolved.yaml (DESIGN.md "Outputs of a run"), written atomically.
#include <filesystem>
#include <string>

#include "swan/sim/scenario.hpp"

namespace swan {

class CsvWriter;

/// Streams telemetry rows into a CsvWriter with the telemetry.csv header (kColumnNames), as
/// RunToDirectory does; for callers that step a Simulation themselves (apps/swan_ros).
class CsvTelemetrySink final : public TelemetrySink {
 public:
  explicit CsvTelemetrySink(CsvWriter& w) : w_(w) {}
  void Write(const TelemetryRow& row) override;

 private:
  CsvWriter& w_;
};

/// Writes `text` to `path` (summary.json, scenario.resolved.yaml). Throws IoError.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

struct RunOutputOptions {
  std::string scenario_file;  ///< where the scenario came from ("" for a preset), for summary.json
  ProgressFn progress{};      ///< optional progress callback
};

/// Runs `m` and writes its outputs into `dir` (created, or replaced whole if it holds a previous
/// SWAN output). Files go to a temporary sibling first and are moved into place at the end; a
/// diverged run keeps its telemetry up to the divergence and says so in summary.json.
/// Throws IoError when the directory cannot be written.
RunResult RunToDirectory(const ScenarioModel& m, const std::filesystem::path& dir,
                         const RunOutputOptions& options = {});

/// summary.json text of a finished run.
std::string SummaryJson(const ScenarioModel& m, const RunResult& r, const std::string& scenario_file);

/// True when the run met its mission and criteria (exit code 0 of `swan run`).
bool RunSucceeded(const RunResult& r);

}  // namespace swan

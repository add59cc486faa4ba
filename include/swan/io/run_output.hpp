#pragma once
/// Running a scenario into an output directory: telemetry.csv, summary.json and
/// scenario.resolved.yaml (docs/telemetry.md), written atomically.
#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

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
  /// Optional flag a signal handler sets to the signal's number: the run stops at its next
  /// progress check (every 1024 plant steps) or before the commit, with RunInterrupted.
  const volatile std::sig_atomic_t* interrupt{nullptr};
};

/// Thrown by RunToDirectory when RunOutputOptions::interrupt was set; nothing has been written
/// (the temporary directory is gone) unless committed() says the output was already in place.
class RunInterrupted : public std::runtime_error {
 public:
  RunInterrupted(int signal, bool committed)
      : std::runtime_error("interrupted by signal " + std::to_string(signal)), signal_(signal), committed_(committed) {}
  int signal() const { return signal_; }
  bool committed() const { return committed_; }

 private:
  int signal_;
  bool committed_;
};

/// Runs `m` and writes its outputs into `dir` (created, or replaced whole if it holds a previous
/// SWAN output). Files go to a temporary sibling first and are moved into place at the end; a
/// diverged run keeps its telemetry up to the divergence and says so in summary.json.
/// Throws IoError when the directory cannot be written, RunInterrupted (above).
RunResult RunToDirectory(const ScenarioModel& m, const std::filesystem::path& dir,
                         const RunOutputOptions& options = {});

/// summary.json text of a finished run.
std::string SummaryJson(const ScenarioModel& m, const RunResult& r, const std::string& scenario_file);

/// True when the run met its mission and criteria (exit code 0 of `swan run`).
bool RunSucceeded(const RunResult& r);

}  // namespace swan

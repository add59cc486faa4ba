#pragma once
/// Running a scenario into an output directory: telemetry.csv, summary.json and
/// scenario.resolved.yaml (DESIGN.md "Outputs of a run"), written atomically.
#include <filesystem>
#include <string>

#include "swan/sim/scenario.hpp"

namespace swan {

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

#pragma once
// Each subcommand registers itself on the CLI11 app. A handler stores its exit code in `exit_code`
// (0 success, 1 ran but failed its criteria, 2 bad input).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace swan {
struct ScenarioModel;
}

namespace swan::cli {

void AddWristCommand(CLI::App& app, int& exit_code);  // cmd_wrist.cpp
void AddRunCommands(CLI::App& app, int& exit_code);   // cmd_run.cpp: run, validate
void AddReproduceCommand(CLI::App& app, int& exit_code);  // cmd_reproduce.cpp: reproduce, plot
void AddBenchCommand(CLI::App& app, int& exit_code);      // cmd_bench.cpp
void AddSweepCommand(CLI::App& app, int& exit_code);  // cmd_sweep.cpp: sweep (python3 -m swan.sweep)

/// Loads and validates a scenario file with overrides; prints every violation to stderr and
/// returns false on bad input.
bool LoadAndBuild(const std::string& path, const std::vector<std::string>& overrides,
                  ScenarioModel& model);

}  // namespace swan::cli

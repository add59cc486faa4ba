#pragma once
// Each subcommand registers itself on the CLI11 app. A handler stores its exit code in `exit_code`
// (0 success, 1 ran but failed its criteria, 2 bad input).
#include <CLI/CLI.hpp>
#include <csignal>
#include <string>
#include <vector>

namespace swan {
struct ScenarioModel;
}

namespace swan::cli {

void AddWristCommand(CLI::App& app, int& exit_code);      // cmd_wrist.cpp
void AddRunCommands(CLI::App& app, int& exit_code);       // cmd_run.cpp: run, validate
void AddReproduceCommand(CLI::App& app, int& exit_code);  // cmd_reproduce.cpp: reproduce, plot
void AddBenchCommand(CLI::App& app, int& exit_code);      // cmd_bench.cpp
void AddSweepCommand(CLI::App& app, int& exit_code);      // cmd_sweep.cpp: sweep (python3 -m swan.sweeps)
void AddMarginsCommand(CLI::App& app, int& exit_code);    // cmd_margins.cpp: margins (docs/analysis.md)
void AddTuneCommand(CLI::App& app, int& exit_code);       // cmd_tune.cpp: tune (docs/analysis.md §9)
void AddLinearizeCommand(CLI::App& app, int& exit_code);  // cmd_linearize.cpp: linearize (trim, A, B, modes)

/// The signal that asked the command to stop (0: none). Set by the handler CatchStopSignals
/// installs; `run` and `reproduce` pass it to RunToDirectory (RunOutputOptions::interrupt).
extern volatile std::sig_atomic_t g_stop_signal;

/// SIGINT and SIGTERM only record the signal (g_stop_signal): the command stops at its next check,
/// removes its temporary output and exits with 128 + the signal's number (130, 143). The handler
/// is one-shot (SA_RESETHAND): a second signal kills at once, and the next run into the same
/// parent removes what is left (cmd_run.cpp).
void CatchStopSignals();

/// Loads and validates a scenario file with overrides; prints every violation to stderr and
/// returns false on bad input.
bool LoadAndBuild(const std::string& path, const std::vector<std::string>& overrides, ScenarioModel& model);

}  // namespace swan::cli

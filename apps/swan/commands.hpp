#pragma once
// Each subcommand registers itself on the CLI11 app. A handler stores its exit code in `exit_code`
// (0 success, 1 ran but failed its criteria, 2 bad input).
#include <CLI/CLI.hpp>

namespace swan::cli {

void AddWristCommand(CLI::App& app, int& exit_code);  // cmd_wrist.cpp

}  // namespace swan::cli

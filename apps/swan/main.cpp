// swan: the command-line front end. Each subcommand lives in its own cmd_*.cpp; this file only
// wires them up. Exit codes: 0 success, 1 ran but failed its criteria, 2 bad input.
#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SWAN: vectored-thruster AUV simulator and controller"};
  app.require_subcommand(1);
  int exit_code = 0;
  swan::cli::AddRunCommands(app, exit_code);
  swan::cli::AddWristCommand(app, exit_code);
  swan::cli::AddReproduceCommand(app, exit_code);
  swan::cli::AddBenchCommand(app, exit_code);
  swan::cli::AddSweepCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}

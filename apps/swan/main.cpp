// swan: the command-line front end. Each subcommand lives in its own cmd_*.cpp; this file only
// wires them up. Exit codes: 0 success, 1 ran but failed its criteria, 2 bad input.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace {

/// Edit distance (insertions, deletions, substitutions, adjacent swaps) between two words.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

/// The message for a word where a subcommand is expected but none has that name, or nullopt when
/// the command line names known subcommands (CLI11 then reports anything else). Follows the
/// words from the start to the first option or to a subcommand that takes no subcommands.
std::optional<std::string> UnknownSubcommand(const CLI::App& app, int argc, char** argv) {
  const CLI::App* at = &app;
  std::string path = "swan";
  for (int k = 1; k < argc; ++k) {
    const std::string word = argv[k];
    const std::vector<const CLI::App*> subs = at->get_subcommands([](const CLI::App*) { return true; });
    if (word.empty() || word[0] == '-' || subs.empty()) return std::nullopt;
    const auto found = std::find_if(subs.begin(), subs.end(), [&](const CLI::App* s) { return s->get_name() == word; });
    if (found != subs.end()) {
      at = *found;
      path += " " + word;
      continue;
    }
    std::string msg = path + ": unknown subcommand '" + word + "'";
    const CLI::App* best = nullptr;
    std::size_t best_d = 0;
    for (const CLI::App* s : subs) {
      const std::size_t dist = EditDistance(word, s->get_name());
      if (best == nullptr || dist < best_d) {
        best = s;
        best_d = dist;
      }
    }
    if (best != nullptr && best_d <= std::max<std::size_t>(1, best->get_name().size() / 3)) {
      msg += "; did you mean '" + best->get_name() + "'?";
    } else {
      msg += "; one of:";
      for (const CLI::App* s : subs) msg += " " + s->get_name();
    }
    return msg;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SWAN: vectored-thruster AUV simulator and controller"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("swan ") + SWAN_VERSION);
  // One line per parse error, like every other message of swan.
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return "swan: " + std::string(e.what()) + "\n"; });
  int exit_code = 0;
  swan::cli::AddRunCommands(app, exit_code);
  swan::cli::AddWristCommand(app, exit_code);
  swan::cli::AddReproduceCommand(app, exit_code);
  swan::cli::AddBenchCommand(app, exit_code);
  swan::cli::AddSweepCommand(app, exit_code);
  swan::cli::AddMarginsCommand(app, exit_code);
  swan::cli::AddTuneCommand(app, exit_code);
  swan::cli::AddLinearizeCommand(app, exit_code);
  if (const std::optional<std::string> unknown = UnknownSubcommand(app, argc, argv)) {
    std::cerr << *unknown << " (see --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}

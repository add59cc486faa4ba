#pragma once
// Runs the swan binary in a subprocess and captures exit code, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace swan::testing {

struct CliResult {
  int exit_code{-1};
  std::string out;
  std::string err;
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A file of the source tree, by its path relative to the root.
inline std::filesystem::path SourcePath(const std::string& rel) { return std::filesystem::path(SWAN_SOURCE_DIR) / rel; }

/// A path of its own for one test under the temporary directory (`PREFIX_PID_NAME`), removed if a
/// previous run left it there; not created.
inline std::filesystem::path FreshTempPath(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  return d;
}

/// Runs `swan ARGS` (ARGS is passed to /bin/sh, so quote as in a shell).
inline CliResult RunSwan(const std::string& args) {
  namespace fs = std::filesystem;
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() / ("swan_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::create_directories(dir);
  const std::string cmd = std::string(SWAN_CLI_PATH) + " " + args + " >" + (dir / "out").string() + " 2>" +
                          (dir / "err").string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(dir / "out");
  r.err = ReadFile(dir / "err");
  fs::remove_all(dir);
  return r;
}

}  // namespace swan::testing

// `swan sweep SPEC.yaml [--out DIR] [--scheduler ADDR] [--workers N] [--serial] [--resume]
// [--overwrite] [--n N] [--seed S] [--batch-size B]`: runs a sweep spec on Dask by replacing this
// process with `python3 -m swan.sweeps ...` (python/swan/sweeps/, docs/sweeps.md), the Python
// package of this build tree or install prefix on PYTHONPATH. The exit code is Python's.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"

namespace swan::cli {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string spec, out, scheduler;
  int workers{0}, n{0}, batch_size{0};
  long long seed{-1};
  bool serial{false}, resume{false}, overwrite{false};
};

#ifdef SWAN_PYTHON3
constexpr const char* kPython = SWAN_PYTHON3;
#else
constexpr const char* kPython = "/usr/bin/python3";
#endif

/// Directories that may hold the package `swan`, most likely first: $SWAN_PYTHONPATH, then the
/// build tree and the install prefix (the install prefix first when this binary is the installed one).
std::vector<std::string> PackageCandidates() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SWAN_PYTHONPATH"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  std::vector<std::string> build, install;
#ifdef SWAN_BUILD_PYTHON_DIR
  build.emplace_back(SWAN_BUILD_PYTHON_DIR);
#endif
#ifdef SWAN_INSTALL_PYTHON_DIR
  install.emplace_back(SWAN_INSTALL_PYTHON_DIR);
#endif
  bool installed = false;
#if defined(SWAN_INSTALL_BIN_DIR)
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  installed = !ec && fs::weakly_canonical(self.parent_path(), ec) == fs::weakly_canonical(SWAN_INSTALL_BIN_DIR, ec);
#endif
  for (const auto* group : installed ? std::vector{&install, &build} : std::vector{&build, &install}) {
    dirs.insert(dirs.end(), group->begin(), group->end());
  }
  return dirs;
}

bool HasSweepModule(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / "swan" / "__init__.py", ec) &&
         fs::is_regular_file(fs::path(dir) / "swan" / "sweeps" / "__main__.py", ec);
}

void RunSweep(const SweepOptions& o, int& exit_code) {
  const char* env_python = std::getenv("SWAN_PYTHON");
  const std::string python = env_python != nullptr && *env_python != '\0' ? env_python : kPython;
  if (::access(python.c_str(), X_OK) != 0) {
    std::cerr << "swan sweep: the Python interpreter " << python << " is not there or not executable ("
              << std::strerror(errno) << "); set SWAN_PYTHON or configure with -DPython3_EXECUTABLE=...\n"
              << "swan sweep: nothing was run or written\n";
    exit_code = 2;
    return;
  }
  std::string package;
  std::string tried;
  for (const std::string& d : PackageCandidates()) {
    if (HasSweepModule(d)) {
      package = d;
      break;
    }
    tried += "\n  " + d;
  }
  if (package.empty()) {
    std::cerr << "swan sweep: the Python package swan (with swan/sweeps/__main__.py) was not found; looked in:"
              << (tried.empty() ? std::string("\n  (no candidate directory)") : tried)
              << "\nBuild it (-DSWAN_BUILD_PYTHON=ON), install it, or set SWAN_PYTHONPATH to the directory "
                 "holding swan/\nswan sweep: nothing was run or written\n";
    exit_code = 2;
    return;
  }

  std::vector<std::string> args{python, "-m", "swan.sweeps", o.spec};
  auto opt = [&args](const char* name, const std::string& value, bool given) {
    if (!given) return;
    args.emplace_back(name);
    args.push_back(value);
  };
  opt("--out", o.out, !o.out.empty());
  opt("--scheduler", o.scheduler, !o.scheduler.empty());
  opt("--workers", std::to_string(o.workers), o.workers > 0);
  opt("--n", std::to_string(o.n), o.n > 0);
  opt("--seed", std::to_string(o.seed), o.seed >= 0);
  opt("--batch-size", std::to_string(o.batch_size), o.batch_size > 0);
  if (o.serial) args.emplace_back("--serial");
  if (o.resume) args.emplace_back("--resume");
  if (o.overwrite) args.emplace_back("--overwrite");

  const char* old = std::getenv("PYTHONPATH");
  const std::string pp = package + (old != nullptr && *old != '\0' ? ":" + std::string(old) : std::string());
  ::setenv("PYTHONPATH", pp.c_str(), 1);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  ::execv(python.c_str(), argv.data());
  std::cerr << "swan sweep: cannot run " << python << ": " << std::strerror(errno) << "\n";
  exit_code = 2;
}

}  // namespace

void AddSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a Monte Carlo / grid sweep spec on Dask (python3 -m swan.sweeps; docs/sweeps.md)");
  cmd->add_option("spec", o->spec, "sweep spec file (YAML)")->required();
  cmd->add_option("--out", o->out, "output directory (default: the spec's name plus -sweep)");
  cmd->add_option("--scheduler", o->scheduler, "Dask scheduler address tcp://HOST:PORT (default: a local cluster)");
  cmd->add_option("--workers", o->workers, "local cluster size (default: the CPU count)")->check(CLI::Range(1, 4096));
  cmd->add_flag("--serial", o->serial, "run every row in one process, without Dask");
  cmd->add_flag("--resume", o->resume, "continue the sweep in --out; finished rows are not run again");
  cmd->add_flag("--overwrite", o->overwrite, "replace a sweep already in --out");
  cmd->add_option("--n", o->n, "samples per grid point (replaces the spec's n)")->check(CLI::Range(1, 100000000));
  cmd->add_option("--seed", o->seed, "random seed (replaces the spec's seed)")
      ->check(CLI::Range(0LL, 9223372036854775807LL));
  cmd->add_option("--batch-size", o->batch_size, "rows per Dask task (default 1)")->check(CLI::Range(1, 1000000));
  cmd->callback([o, &exit_code]() { RunSweep(*o, exit_code); });
}

}  // namespace swan::cli

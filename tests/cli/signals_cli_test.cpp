// `swan run` and `swan reproduce` when they are stopped from outside (issue 18, classes 3 and 5):
// SIGINT and SIGTERM clean up and exit 130 / 143; SIGKILL leaves a temporary directory that the next run into the
// same parent removes; a full disk with missing parent directories leaves nothing, the parents
// included. The kill is sent once the run's temporary telemetry file exists (polled, no sleep
// used to synchronise); the only clock is a hang guard.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_runner.hpp"
#include "support/test_outputs.hpp"

namespace fs = std::filesystem;
using swan::testing::RunSwan;

namespace {

fs::path Source(const std::string& rel) { return swan::testing::SourcePath(rel); }

fs::path FreshDir(const std::string& name) {
  const fs::path d = swan::testing::FreshTempPath("swan_signals", name);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// Starts the swan CLI with `args`, stdout and stderr to /dev/null, with `env` (NAME=VALUE) added
/// to its environment when given.
pid_t StartSwan(std::vector<std::string> args, const char* env = nullptr) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 1);
    ::dup2(null, 2);
    if (env != nullptr) ::putenv(const_cast<char*>(env));
    std::vector<char*> argv{const_cast<char*>(SWAN_CLI_PATH)};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(SWAN_CLI_PATH, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Starts `swan run` of a long mission into parent/out.
pid_t StartLongRun(const fs::path& parent) {
  return StartSwan({"run", Source("scenarios/paper/fig8_dock_free.yaml").string(), "--out", (parent / "out").string(),
                    "--set", "simulation.duration=100000", "--set", "simulation.stop_when_complete=false"});
}

/// Starts `swan reproduce` of two experiments, one at a time, into parent/out; the test hook
/// SWAN_TEST_HOLD_AFTER_EXPERIMENTS=1 holds it after the first until a signal comes.
pid_t StartHeldReproduction(const fs::path& parent) {
  return StartSwan({"reproduce", "--only", "fig4_sine_comp", "--only", "wobble_duct", "--jobs", "1", "--no-report",
                    "--out", (parent / "out").string()},
                   "SWAN_TEST_HOLD_AFTER_EXPERIMENTS=1");
}

/// Waits until a temporary directory `.swan-tmp-*` of `parent` satisfies `ready`; false after the
/// hang guard.
template <class Ready>
bool WaitForTemporary(const fs::path& parent, Ready ready) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < give_up) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(parent, ec)) {
      if (e.path().filename().string().rfind(".swan-tmp-", 0) == 0 && ready(e.path())) return true;
    }
    std::this_thread::yield();
  }
  return false;
}

/// The run's temporary directory holds telemetry rows.
bool WaitForTelemetry(const fs::path& parent) {
  return WaitForTemporary(parent, [](const fs::path& tmp) {
    std::error_code ec;
    return fs::file_size(tmp / "telemetry.csv", ec) > 4096 && !ec;
  });
}

/// The reproduction's first experiment is complete inside its temporary directory (where the hook
/// holds it).
bool WaitForFirstExperiment(const fs::path& parent) {
  return WaitForTemporary(parent, [](const fs::path& tmp) {
    std::error_code ec;
    return fs::exists(tmp / "fig4_sine_comp" / "summary.json", ec);
  });
}

int ExitCodeAfter(pid_t pid, int signal) {
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1000;
}

TEST(SignalsCli, SigtermAndSigintRemoveTheTemporaryOutputAndExitWith128PlusTheSignal) {
  for (const auto& [signal, code] : {std::pair{SIGTERM, 143}, std::pair{SIGINT, 130}}) {
    SCOPED_TRACE(signal);
    const fs::path parent = FreshDir("stop_" + std::to_string(signal));
    const pid_t pid = StartLongRun(parent);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitForTelemetry(parent));
    EXPECT_EQ(ExitCodeAfter(pid, signal), code);
    EXPECT_TRUE(Entries(parent).empty()) << Entries(parent).front();
    swan::testing::RemoveUnlessKept(parent);
  }
}

TEST(SignalsCli, ReproduceStoppedBySigtermOrSigintLeavesNothingAndExitsWith128PlusTheSignal) {
  for (const auto& [signal, code] : {std::pair{SIGTERM, 143}, std::pair{SIGINT, 130}}) {
    SCOPED_TRACE(signal);
    const fs::path parent = FreshDir("reproduce_" + std::to_string(signal));
    const pid_t pid = StartHeldReproduction(parent);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitForFirstExperiment(parent));
    EXPECT_EQ(ExitCodeAfter(pid, signal), code);
    EXPECT_TRUE(Entries(parent).empty()) << Entries(parent).front();  // no out, no .swan-tmp-*
    swan::testing::RemoveUnlessKept(parent);
  }
}

TEST(SignalsCli, AHeldReproductionFinishesWholeWithoutASignalIfTheHookIsOff) {
  // The same two experiments without the hook: the hold is the only thing that stopped them above.
  const fs::path parent = FreshDir("reproduce_whole");
  const auto r = RunSwan("reproduce --only fig4_sine_comp --only wobble_duct --jobs 1 --no-report --out " +
                         (parent / "out").string());
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_EQ(Entries(parent), std::vector<std::string>{"out"});
  EXPECT_TRUE(fs::exists(parent / "out" / "reproduction.json"));
  EXPECT_TRUE(fs::exists(parent / "out" / "wobble_duct" / "summary.json"));
  swan::testing::RemoveUnlessKept(parent);
}

TEST(SignalsCli, AfterASigkillTheNextRunIntoTheSameParentRemovesTheDebris) {
  const fs::path parent = FreshDir("kill");
  const pid_t pid = StartLongRun(parent);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitForTelemetry(parent));
  EXPECT_EQ(ExitCodeAfter(pid, SIGKILL), -SIGKILL);
  ASSERT_EQ(Entries(parent).size(), 1u);  // the killed run's temporary directory
  const auto r = RunSwan("run " + Source("scenarios/paper/fig4_sine_comp.yaml").string() + " --out " +
                         (parent / "out").string() + " --set simulation.duration=1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Entries(parent), std::vector<std::string>{"out"});
  swan::testing::RemoveUnlessKept(parent);
}

TEST(SignalsCli, AFullDiskWithMissingParentsLeavesNothingNotEvenTheParents) {
  // RLIMIT_FSIZE stands in for the full disk: a write past 64 KiB fails with EFBIG (SIGXFSZ is
  // ignored, so the write returns the error instead of killing the process).
  const fs::path parent = FreshDir("full");
  const std::string cmd = "sh -c 'trap \"\" XFSZ; ulimit -f 128; exec " + std::string(SWAN_CLI_PATH) + " run " +
                          Source("scenarios/paper/fig4_sine_comp.yaml").string() + " --out " +
                          (parent / "a" / "b" / "out").string() + " --set simulation.duration=60' >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_TRUE(Entries(parent).empty()) << Entries(parent).front();
  swan::testing::RemoveUnlessKept(parent);
}

}  // namespace

#!/usr/bin/env bash
# Runs the tests that touch threads, processes, signals or clocks (the Python suite and the C++
# simulation tests) with the machine made slower and then "faster" than it is, to show that no
# test depends on the machine's speed (docs/reliability.md, "Tests and machine speed").
#   slowed: everything pinned to one core that a busy loop competes for, hang guards x4;
#   sped:   SWAN_TEST_SPEED=8, the Python observers 8x heavier, so that relative to them the
#           simulator runs 8x faster than on this machine.
# Needs the release build (scripts/build.sh release). Usage: scripts/test_timing.sh [slowed|sped|both]
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-both}"
build=build/release
[ -x "$build/apps/swan/swan" ] || { echo "test_timing: build first (scripts/build.sh release)" >&2; exit 2; }
# A ctest -R regex. By default the tests that start threads or processes, send signals or read a
# clock (docs/reliability.md): the Python suite, the ROS node, the CLI tests (each runs the swan
# binary), the benchmark smokes, the thread tests of the simulation and of the output directory,
# and the simulation's wall-clock limit. The rest of the suite is single-threaded arithmetic that
# no machine speed can change; "." selects everything. A new test that starts a thread or a
# process, or reads a clock, must be named here (or in a suite named here) to be slowed and sped.
default_select='^(python_tests|ros_.*|.*_bench_smoke|(BenchCli|LinearizeCli|MarginsCli|RunCli|SignalsCli|TuneCli|WristCli|ConfigCorpus|ScenarioDocs|Determinism|OutputDirTest|Simulation)\..*)$'
select="${SWAN_TIMING_TESTS:-$default_select}"
# The repository checks read files, not the clock (tests/repo): the plain suite runs them once.
skip="^repo_checks$"

slowed() {
  taskset -c 0 bash -c 'while :; do :; done' &
  local hog=$!
  trap 'kill $hog 2>/dev/null || true' RETURN
  echo "test_timing: slowed (one core shared with a busy loop)"
  SWAN_TEST_TIMEOUT_SCALE=4 taskset -c 0 ctest --test-dir "$build" -R "$select" -E "$skip" --output-on-failure --timeout 6000
}

sped() {
  echo "test_timing: sped (SWAN_TEST_SPEED=8)"
  SWAN_TEST_SPEED=8 ctest --test-dir "$build" -R "$select" -E "$skip" --output-on-failure
}

case "$mode" in
  slowed) slowed ;;
  sped) sped ;;
  both) slowed; sped ;;
  *) echo "test_timing: unknown mode '$mode' (slowed, sped, both)" >&2; exit 2 ;;
esac

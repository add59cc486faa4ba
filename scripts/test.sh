#!/usr/bin/env bash
# Builds SWAN and runs every test: the C++ suite under ASan + UBSan (build/asan), bounded
# libFuzzer runs on the scenario loader, the --set overrides and the ROS node's command parsing
# (build/fuzz, clang), bounded mutation fuzzes of the sweep spec parser and the Python entry points
# (swan.run, swan.Simulation), then the release build's tests that touch threads, processes,
# signals or clocks slowed and sped (scripts/test_timing.sh), and its whole suite (CTest, the
# Python suite included) as is.
# Quiet on success, loud on failure; the last lines printed are the release ctest summary.
#   SWAN_FUZZ_SECONDS=60 (fuzzing time, 0 = skip)   SWAN_SKIP_SANITIZERS=1 (release suite only)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
fuzz_seconds="${SWAN_FUZZ_SECONDS:-60}"
half_seconds=$(( (fuzz_seconds + 1) / 2 ))  # the ROS-command and Python-API fuzzers
log_dir="$(mktemp -d "${TMPDIR:-/tmp}/swan_test.XXXXXX")"
trap 'rm -rf "$log_dir"' EXIT

# Runs "$@" with its output in a log; prints the log (and fails) only when the command fails.
quiet() {
  local name="$1"; shift
  local start=$SECONDS
  if ! "$@" >"$log_dir/$name.log" 2>&1; then
    echo "swan test: step '$name' FAILED; its output:" >&2
    cat "$log_dir/$name.log" >&2
    echo "swan test: step '$name' FAILED (see above)" >&2
    exit 1
  fi
  echo "swan test: $name ok ($((SECONDS - start)) s)"
}

# fuzz_target STEP TARGET CORPUS SECONDS MAX_LEN WHAT: one bounded libFuzzer run of
# build/fuzz/tests/fuzz/TARGET (findings go to build/fuzz/artifacts), then its execution count.
fuzz_target() {
  local step="$1" target="$2" corpus="$3" seconds="$4" max_len="$5" what="$6"
  quiet "$step" "build/fuzz/tests/fuzz/$target" "$corpus" -max_total_time="$seconds" \
    -rss_limit_mb=2048 -timeout=10 -max_len="$max_len" -print_final_stats=1 \
    -artifact_prefix="$PWD/build/fuzz/artifacts/"
  local execs
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log_dir/$step.log" | tail -1)"
  echo "swan test: fuzzed $what for ${seconds} s: ${execs:-?} executions, no finding"
}

scripts/deps.sh

if [ "${SWAN_SKIP_SANITIZERS:-0}" != 1 ]; then
  # 1. The whole C++ suite under AddressSanitizer + UndefinedBehaviorSanitizer (Debug). The
  #    install test is left to the release suite: the installed package carries no sanitizer flags.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  quiet asan-configure cmake --preset asan
  quiet asan-build cmake --build --preset asan -- -j"$jobs"
  quiet asan-ctest ctest --test-dir build/asan -j"$jobs" --output-on-failure --timeout 1500 -LE install

  # 2. libFuzzer on the scenario loader, seeded with every shipped and every bad scenario.
  if [ "$fuzz_seconds" -gt 0 ]; then
    quiet fuzz-configure cmake --preset fuzz
    quiet fuzz-build cmake --build --preset fuzz -- -j"$jobs"
    corpus="$log_dir/corpus"
    artifacts="$PWD/build/fuzz/artifacts"
    mkdir -p "$corpus" "$artifacts"
    find scenarios tests/config/bad -name '*.yaml' | while read -r f; do
      cp "$f" "$corpus/$(echo "$f" | tr '/' '_')"
    done
    fuzz_target fuzz-run scenario_fuzz "$corpus" "$fuzz_seconds" 16384 "the scenario loader"
    # `--set` overrides: one override per line of the input, on a small valid scenario.
    override_corpus="$log_dir/override_corpus"
    cp -r tests/fuzz/override_seeds "$override_corpus"
    fuzz_target fuzz-overrides override_fuzz "$override_corpus" "$fuzz_seconds" 4096 "the --set overrides"
    # The ROS node's command parsing (cmd_vehicle arrays, dock goals) through its bridge, for half
    # the time: its inputs are short programs of numbers, and the bridge steps a simulation each.
    ros_corpus="$log_dir/ros_corpus"
    mkdir -p "$ros_corpus"
    fuzz_target fuzz-ros-commands ros_command_fuzz "$ros_corpus" "$half_seconds" 512 "the ROS command parsing"
  fi
  unset ASAN_OPTIONS UBSAN_OPTIONS
fi

# 3. The release build; its suite once on one core shared with a busy loop and once with the
#    simulator made relatively faster (docs/reliability.md "Tests and machine speed"), then as is
#    (the README's numbers come from this build).
quiet release-build scripts/build.sh release
# 4. The sweep spec parser (Python), mutation-fuzzed for the same bounded time.
if [ "$fuzz_seconds" -gt 0 ]; then
  python="$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' build/release/CMakeCache.txt)"
  quiet fuzz-sweep-specs env PYTHONPATH=build/release/python "${python:-python3}" tests/fuzz/sweep_spec_fuzz.py \
    --seconds "$fuzz_seconds" --artifacts build/fuzz/artifacts
  echo "swan test: $(grep '^sweep_spec_fuzz:' "$log_dir/fuzz-sweep-specs.log")"
  # The Python entry points (swan.run, swan.Simulation), for half the time.
  quiet fuzz-python-api env PYTHONPATH=build/release/python "${python:-python3}" tests/fuzz/python_api_fuzz.py \
    --seconds "$half_seconds" --artifacts build/fuzz/artifacts
  echo "swan test: $(grep '^python_api_fuzz:' "$log_dir/fuzz-python-api.log")"
fi
quiet timing-slowed-sped scripts/test_timing.sh both
ctest --preset release -j"$jobs"

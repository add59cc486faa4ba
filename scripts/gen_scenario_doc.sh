#!/usr/bin/env bash
# Regenerates docs/scenario.md from the keys the code declares: the table of shared ranges
# (`swan scenario-keys --ranges`) and the table of every key (`swan scenario-keys`).
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/apps/swan/swan}"
{
  cat docs/scenario_intro.md
  "$bin" scenario-keys --ranges
  echo
  echo "## Every key"
  echo
  "$bin" scenario-keys
} > docs/scenario.md

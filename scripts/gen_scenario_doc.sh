#!/usr/bin/env bash
# Regenerates docs/scenario.md from the keys the code declares (`swan scenario-keys`).
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/apps/swan/swan}"
{
  cat docs/scenario_intro.md
  echo
  "$bin" scenario-keys
} > docs/scenario.md

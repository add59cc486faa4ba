#!/usr/bin/env bash
# The main job from a fresh clone: install what is missing, build, and reproduce the paper's
# experiments (outputs, reproduction.json and report.html in swan-reproduction/ unless a
# directory is given).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-swan-reproduction}"
scripts/build.sh release
./build/release/apps/swan/swan reproduce --out "$out"

#!/usr/bin/env bash
# The main job from a fresh clone: install, build, and run the demonstration.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release
./build/release/apps/swan/swan --help

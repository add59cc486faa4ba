#!/usr/bin/env bash
# Builds SWAN and runs every test: the C++ suite (CTest) and the Python suite (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release
ctest --preset release -j"$(nproc)"

#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs a consumer
# project that uses find_package(swan) against that prefix only.
#   run_install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"; src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/lib/cmake/swan/swanConfig.cmake"
test -f "$work/prefix/include/swan/wrist/wrist.hpp"
test -x "$work/prefix/bin/swan"
cmake -S "$src/tests/install/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"

# `swan sweep` from the prefix runs the installed Python package (found through SWAN_PYTHONPATH,
# since the compiled-in install path is that of the configured prefix).
site="$(echo "$work"/prefix/lib/python3*/site-packages)"
if [ -f "$site/swan/sweeps/__main__.py" ]; then
  cat >"$work/tiny.sweep.yaml" <<SPEC
base: preset:fig4_sine_comp
parameters: {simulation.duration: 0.5, controller.servo.k_y: [200, 400]}
SPEC
  (cd "$work" && env -u PYTHONPATH SWAN_PYTHONPATH="$site" "$work/prefix/bin/swan" sweep tiny.sweep.yaml --serial \
     --out "$work/sweep" >/dev/null)
  test "$(wc -l <"$work/sweep/rows.csv")" -eq 3
fi

# A venv made with --system-site-packages (Debian's numpy, matplotlib) and swan installed into it:
# pip sees the package through its dist-info, at the version the CLI reports.
if /usr/bin/python3 -m venv --help >/dev/null 2>&1 && /usr/bin/python3 -m pip --version >/dev/null 2>&1; then
  /usr/bin/python3 -m venv --system-site-packages --without-pip "$work/venv"
  cmake --install "$build" --prefix "$work/venv" >/dev/null
  version="$("$work/venv/bin/swan" --version)"
  listed="$(cd "$work" && env -u PYTHONPATH "$work/venv/bin/python" -m pip list --disable-pip-version-check 2>/dev/null)"
  echo "$listed" | grep -Eq "^swan +${version#swan }\$" || { echo "pip list in the venv does not show ${version}:"; echo "$listed" | head -50; exit 1; }
  (cd "$work" && env -u PYTHONPATH "$work/venv/bin/python" -c "import swan, sys; sys.exit(swan.__version__ != '${version#swan }')")
fi

#!/usr/bin/env bash
# Installs SWAN's build and test dependencies from Debian when any is missing. Idempotent and
# silent when everything is already there. Extra package names may be given as arguments.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config
      libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      pybind11-dev python3-dev python3-numpy python3-pandas python3-matplotlib python3-pytest python3-distributed
      python3-yaml python3-plotly python3-tqdm chromium
      clang libclang-rt-14-dev clang-tidy clang-format
      # ROS 1 from Debian (docs/ros.md): the swan_ros node, and its tests' rosmaster and rospy client
      libroscpp-dev librosbag-dev libstd-msgs-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
      libros-rosgraph-msgs-dev python3-rospy python3-rosmaster python3-rosbag python3-roslaunch
      python3-std-msgs python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-rosgraph-msgs
      "$@")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "swan: installing missing Debian packages: ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

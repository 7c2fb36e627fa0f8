#!/usr/bin/env bash
# The one list of tpg-explain's system dependencies (Debian 12 packages). Idempotent: it installs
# only what is missing, and does nothing (quickly) when everything is there. Run as root.
set -euo pipefail

packages=(
  build-essential cmake make pkg-config git
  clang libclang-rt-14-dev clang-format clang-tidy   # sanitizer/fuzz builds and lint
  nlohmann-json3-dev libcli11-dev libeigen3-dev libboost-graph-dev
  libgraphviz-dev graphviz libosmesa6-dev libpng-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-dev python3-numpy pybind11-dev python3-pybind11 python3-pytest   # the Python module
  python3-venv python3-pip python3-setuptools python3-wheel                 # its offline install
  gcc-arm-none-eabi libnewlib-arm-none-eabi          # codegen's Cortex-M4 build and sizes
  chromium                                            # browser tests of the HTML report
  libopenmpi-dev openmpi-bin                          # training over several processes (core/dist)
)
# Node.js and npm drive the browser tests. Debian's nodejs and npm packages are used unless a
# Node.js with npm is already installed (another packaging of nodejs conflicts with Debian's npm).
if ! command -v node > /dev/null 2>&1 || ! command -v npm > /dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

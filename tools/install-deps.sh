#!/usr/bin/env bash
# Installs the Debian packages asmv needs to build and test. Idempotent: packages already
# present are left alone and apt is not touched when nothing is missing.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config make
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # command line, formats, logging
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  # planner: arbitrary-precision counts
  libgmp-dev
  # geometry, physics, robots
  libeigen3-dev libbullet-dev libassimp-dev
  liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  # rendering: offscreen OpenGL, PNG files; the report's precedence graph (dot)
  libosmesa6-dev libpng-dev graphviz
)

if [[ ! -r /etc/debian_version ]] || ! command -v dpkg-query >/dev/null; then
  echo "install-deps: this script installs Debian packages with apt-get; this is not Debian." >&2
  echo "install-deps: install the equivalents of: ${packages[*]}" >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root (or: sudo $0) to install them with apt-get" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"

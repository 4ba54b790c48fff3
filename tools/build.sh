#!/usr/bin/env bash
# Configures and builds asmv (Release) in build/ with Ninja. Extra arguments go to CMake's
# configure step, e.g. tools/build.sh -DASMV_BUILD_BENCHMARKS=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"

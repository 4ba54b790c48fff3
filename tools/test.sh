#!/usr/bin/env bash
# Runs the whole test suite: installs missing packages, builds, runs every test with CTest.
# Tests that need ../shared/data skip with a message when it is absent, and fail instead
# when ASMV_REQUIRE_SHARED_DATA=1 (as in CI). So do the tests that need a program only tests
# use: Chromium (the report's browser test) and Open MPI (the MPI driver's tests, which also
# need asmv built with MPI). They are installed here, as root, when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh

test_packages=(chromium openmpi-bin libopenmpi-dev)
missing=()
for p in "${test_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} > 0)); then
  if [[ $(id -u) -eq 0 ]]; then
    echo "test: installing what only the tests need: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "test: missing ${missing[*]}: the browser and MPI tests will skip (run as root to" \
      "install them)" >&2
  fi
fi

if command -v mpirun >/dev/null &&
  dpkg-query -W -f='${Status}' libopenmpi-dev 2>/dev/null | grep -q "install ok installed"; then
  bash tools/build.sh -DASMV_WITH_MPI=ON
else
  bash tools/build.sh
fi
ctest --test-dir build --output-on-failure -j "$(nproc)"

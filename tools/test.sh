#!/usr/bin/env bash
# Runs the whole test suite: installs missing packages, builds, runs every test with CTest.
# Tests that need ../shared/data skip with a message when it is absent, and fail instead
# when ASMV_REQUIRE_SHARED_DATA=1 (as in CI). So do the tests of the MPI driver when asmv
# is built without MPI: Open MPI, which only they need, is installed here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh

mpi_packages=(openmpi-bin libopenmpi-dev)
mpi_missing=()
for p in "${mpi_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    mpi_missing+=("$p")
  fi
done
if ((${#mpi_missing[@]} > 0)); then
  if [[ $(id -u) -eq 0 ]]; then
    echo "test: installing Open MPI for the MPI tests: ${mpi_missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${mpi_missing[@]}"
  else
    echo "test: Open MPI missing (${mpi_missing[*]}); the MPI tests will skip (run as root to install)" >&2
  fi
fi

if command -v mpirun >/dev/null && dpkg-query -W -f='${Status}' libopenmpi-dev 2>/dev/null | grep -q "install ok installed"; then
  bash tools/build.sh -DASMV_WITH_MPI=ON
else
  bash tools/build.sh
fi
ctest --test-dir build --output-on-failure -j "$(nproc)"

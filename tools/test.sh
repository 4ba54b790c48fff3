#!/usr/bin/env bash
# Runs the whole test suite: installs missing packages, builds, runs every test with CTest.
# Tests that need ../shared/data skip with a message when it is absent, and fail instead
# when ASMV_REQUIRE_SHARED_DATA=1 (as in CI).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"

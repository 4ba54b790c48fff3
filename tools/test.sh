#!/usr/bin/env bash
# Runs the whole test suite: installs missing packages, builds, runs every test with CTest.
# Tests that need ../shared/data skip with a message when it is absent, and fail instead
# when ASMV_REQUIRE_SHARED_DATA=1 (as in CI). The report's browser test needs Chromium,
# installed here as root; without it that test skips (fails under ASMV_REQUIRE_SHARED_DATA).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
if ! command -v chromium >/dev/null; then
  if [[ $(id -u) -eq 0 ]]; then
    echo "test: installing chromium for the report's browser test"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium ||
      { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium; }
  else
    echo "test: chromium is missing (the report's browser test needs it): run as root, or" \
      "apt-get install chromium" >&2
  fi
fi
bash tools/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"

#!/usr/bin/env bash
# Installs what is missing, builds asmv and runs the main job on a shipped scene: the
# die-set's taught assembly replayed with the robot, its precedence extracted from the
# geometry (the paper's Table 1), every feasible sequence validated by physics and the
# report written (its index.html opens in any browser).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
out="${1:-/tmp/asmv-die-set}"
echo
echo "== asmv run scenes/die-set -o $out"
build/asmv run scenes/die-set -o "$out" --jobs "$(nproc)"
echo
echo "open $out/index.html in a browser"

#!/usr/bin/env bash
# Installs what is missing, builds asmv and runs the main job on a shipped scene: the
# die-set's taught assembly replayed with the robot, its precedence extracted from the
# geometry (the paper's Table 1) and every feasible sequence generated.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
echo
echo "== asmv plan scenes/die-set"
build/asmv plan scenes/die-set --timings

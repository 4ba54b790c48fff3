#!/usr/bin/env bash
# Installs what is missing, builds asmv and runs the main job on a shipped example.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
echo
echo "== asmv matrix --precedence tests/data/precedence/die-set.yaml"
build/asmv matrix --precedence tests/data/precedence/die-set.yaml
echo
echo "== asmv sequences --precedence tests/data/precedence/die-set.yaml"
build/asmv sequences --precedence tests/data/precedence/die-set.yaml

#!/usr/bin/env bash
# The parser and planner tests and the fuzz regression inputs (tests/data/fuzz) under
# AddressSanitizer and UBSan (ASMV_SANITIZE=ON, gcc): builds only those test executables in
# build-asan/ and runs each; any memory error, leak or undefined behaviour fails the run.
# The scene, trace, keyframe and candidate readers are reached through the fuzz regression
# test, which is linked with them alone, so the Bullet-backed rest of sim is not built.
# Called by .ci/run after the normal suite. docs/testing.md, "Sanitizers".
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
tests=(
  tests/planner/planner_test
  tests/parts/parts_test
  tests/robots/robots_robot_model_test
  tests/fuzz/fuzz_regression_test
)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DASMV_SANITIZE=ON \
  -DASMV_BUILD_BENCHMARKS=OFF >/dev/null
targets=()
for test in "${tests[@]}"; do targets+=("$(basename "$test")"); done
cmake --build "$build" -j "${ASMV_JOBS:-$(nproc)}" --target "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
# Leaks inside urdfdom and assimp (their error paths) are theirs: docs/testing.md.
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for test in "${tests[@]}"; do
  echo "== $test (AddressSanitizer, UBSan)"
  "$build/$test" --gtest_brief=1
done

#!/usr/bin/env bash
# Fuzzes every parser of asmv with libFuzzer for SECONDS each (default 60): builds the
# targets of tests/fuzz with clang (ASMV_FUZZ=ON, AddressSanitizer and UBSan) in build-fuzz/,
# seeds each corpus from the shipped files, runs the targets one after the other and prints
# per target the executions, executions per second and what was found. A finding (crash,
# timeout, leak, out of memory) is kept in build-fuzz/findings/TARGET/; copy it to
# tests/data/fuzz/TARGET/ once fixed, so that the test suite replays it. Exits 1 when
# anything was found. docs/testing.md, "Fuzzing".
#
#   bash tools/fuzz.sh [SECONDS] [TARGET...]
# Environment: ASMV_FUZZ_JOBS build jobs (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
build=build-fuzz
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(scene keyframes trace_yaml trace_csv precedence urdf stl_binary stl_ascii obj candidates)
fi

if ! command -v clang++ >/dev/null || [ -z "$(find /usr/lib/llvm-*/lib/clang -name 'libclang_rt.fuzzer-x86_64.a' 2>/dev/null)" ]; then
  echo "fuzz.sh: installing clang and its fuzzer runtime" >&2
  apt-get install -y --no-install-recommends clang libclang-rt-dev >/dev/null
fi
CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DASMV_FUZZ=ON \
  -DASMV_BUILD_TESTS=OFF -DASMV_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "${ASMV_FUZZ_JOBS:-2}" --target fuzz_targets

# The seed files of each target, from the shipped scenes, robots and test data.
seeds() {
  local shared=../shared/data
  case "$1" in
    scene) ls scenes/*/scene.yaml ;;
    keyframes) ls scenes/*/keyframes.yaml ;;
    trace_yaml) ls scenes/*/trace.yaml ;;
    trace_csv) ls scenes/*/trace_*.csv ;;
    precedence) ls tests/data/precedence/*.yaml ;;
    urdf)
      ls robots/*/*.urdf
      [ -d "$shared" ] && find "$shared" -name '*.urdf' -size -64k
      ;;
    stl_binary) ls scenes/*/meshes/*.stl ;;
    stl_ascii) ls tests/fuzz/seeds/stl_ascii/* ;;
    obj)
      ls tests/fuzz/seeds/obj/*
      [ -d "$shared" ] && find "$shared" -name '*.obj' -size -64k
      ;;
    candidates) ls tests/fuzz/seeds/candidates/* ;;
  esac
  [ -d "tests/data/fuzz/$1" ] && find "tests/data/fuzz/$1" -type f ! -name README.md
  return 0
}

# Leaks inside urdfdom and assimp (their error paths) are theirs: tests/fuzz/lsan.supp.
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
status=0
printf '%-12s %8s %12s %10s  %s\n' target seconds executions 'exec/s' found
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  findings="$build/findings/$target"
  mkdir -p "$corpus" "$findings"
  seeds "$target" | while read -r seed; do
    cp "$seed" "$corpus/seed-$(basename "$(dirname "$seed")")-$(basename "$seed")"
  done
  log="$build/findings/$target.log"
  marker="$build/findings/.start-$target"
  touch "$marker"
  start=$(date +%s)
  # The target's workspace goes under TMPDIR; libFuzzer ends without running exit handlers.
  export TMPDIR="$PWD/$build/tmp/$target"
  rm -rf "$TMPDIR" && mkdir -p "$TMPDIR"
  "$build/tests/fuzz/fuzz_$target" "$corpus" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1 || true
  elapsed=$(($(date +%s) - start))
  rm -rf "$TMPDIR"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  found=$(find "$findings" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'timeout-*' \
    -o -name 'leak-*' -o -name 'oom-*' -o -name 'slow-unit-*' \) -newer "$marker" -printf '%f ' || true)
  printf '%-12s %8s %12s %10s  %s\n' "$target" "$elapsed" "${runs:-?}" "${rate:-?}" "${found:-nothing}"
  if [ -n "$found" ]; then
    status=1
    grep -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|SUMMARY' "$log" | sed 's/^/    /' || true
  fi
done
exit "$status"

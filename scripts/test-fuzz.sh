#!/usr/bin/env bash
# CI's fuzzing: every libFuzzer target (tests/fuzz) built with Debian's clang under ASan +
# UBSan, started from its seed corpus and regression cases, run with a fixed seed and a fixed
# number of runs. Deterministic: the same tree always runs the same inputs, so an unrelated
# change never turns CI red by chance. New inputs go to a scratch folder, never into the tree.
# Usage: bash scripts/test-fuzz.sh [runs per target, default 20000]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
RUNS="${1:-20000}"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -g" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DSTRATA_FUZZ=ON \
  -DSTRATA_SANITIZE=ON -DSTRATA_WITH_OIIO=OFF -DSTRATA_WITH_ITK=OFF -DSTRATA_WITH_EDITOR=OFF \
  -DSTRATA_BUILD_TESTS=OFF >/dev/null
cmake --build build-fuzz --target fuzz_targets
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "fuzzing (libFuzzer, ASan + UBSan), $RUNS runs per target, seed 1:"
for t in graph set script volume_header jobs; do
  work="build-fuzz/work/$t"
  rm -rf "$work" && mkdir -p "$work"
  # -malloc_limit_mb turns a giant allocation into a finding; -timeout a hang.
  if ! build-fuzz/tests/fuzz/fuzz_$t -seed=1 -runs="$RUNS" -max_len=8192 -timeout=20 \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -artifact_prefix="build-fuzz/work/$t-" \
      "$work" tests/fuzz/corpus/$t tests/fuzz/regressions/$t >"build-fuzz/work/$t.log" 2>&1; then
    tail -40 "build-fuzz/work/$t.log"
    echo "fuzz_$t: FAILED (the input is build-fuzz/work/$t-*; add it to tests/fuzz/regressions/$t)"
    exit 1
  fi
  echo "  fuzz_$t: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "build-fuzz/work/$t.log")"
done

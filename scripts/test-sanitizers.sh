#!/usr/bin/env bash
# The test suite again, built with AddressSanitizer and UndefinedBehaviorSanitizer (any finding
# aborts the test that hit it, so it fails). The GL tests run too, on llvmpipe. The editor is
# left out: its tests need an X server and ImGui/GLFW/X leak by design at exit. Tests labelled
# release_only (long statistical runs, a real Slurm cluster) run in the Release suite alone.
# Usage: bash scripts/test-sanitizers.sh [ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -DNDEBUG" \
  -DSTRATA_SANITIZE=ON -DSTRATA_WITH_EDITOR=OFF >/dev/null
cmake --build build-sanitize
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd build-sanitize
echo "sanitizers (ASan + UBSan):"
ctest --output-on-failure -j2 -LE release_only "$@"

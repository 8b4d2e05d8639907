#!/usr/bin/env bash
# Open-ended fuzzing, for finding what CI's fixed runs do not: each target in turn for
# SECONDS (default 600), growing a corpus under build-fuzz/corpus/<target> (kept between runs,
# never committed; promote inputs worth keeping into tests/fuzz/corpus by hand). A crash, hang
# or giant allocation stops that target and leaves its input in build-fuzz/findings/; make it a
# regression case in tests/fuzz/regressions/<target>/ once fixed.
# Usage: bash scripts/fuzz.sh [SECONDS per target] [TARGET...]
set -uo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-600}"
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(graph set script volume_header jobs)
bash scripts/test-fuzz.sh 1 >/dev/null  # builds build-fuzz (and runs each target once)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p build-fuzz/findings
status=0
for t in "${TARGETS[@]}"; do
  mkdir -p "build-fuzz/corpus/$t"
  echo "fuzz_$t for ${SECONDS_EACH}s ..."
  build-fuzz/tests/fuzz/fuzz_$t -max_total_time="$SECONDS_EACH" -max_len=8192 -timeout=20 \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/findings/$t-" "build-fuzz/corpus/$t" tests/fuzz/corpus/$t \
    tests/fuzz/regressions/$t >"build-fuzz/findings/$t.log" 2>&1 || status=1
  grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|ERROR|SUMMARY" "build-fuzz/findings/$t.log" | tail -4
done
exit $status

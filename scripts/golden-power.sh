#!/usr/bin/env bash
# The golden tests' power, measured: every test in tests/golden/ over 20 independent runs of the
# unchanged graph (each must pass: the false-alarm check) and every perturbation its settings
# list (each must turn its layers red) over 5 runs, all variants of a graph in one process.
# Writes build/golden-power/power.md (the table in docs/golden-tests.md) and power.xml (JUnit); exits non-zero
# when a false alarm or a missed perturbation occurs. Rerun whenever references change. About
# an hour on 2 llvmpipe cores (final.yaml's Scatter dominates); fewer runs:
#   bash scripts/golden-power.sh --runs 5 --perturb-runs 2 [tests/golden/preview.golden.yaml]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
runs=20
perturb_runs=5
tests=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --perturb-runs) perturb_runs=$2; shift 2 ;;
    *) tests+=("$1"); shift ;;
  esac
done
[ ${#tests[@]} -gt 0 ] || tests=(tests/golden)
mkdir -p build/golden-power
status=0
./build/app/strata test "${tests[@]}" --perturb --runs "$runs" --perturb-runs "$perturb_runs" \
  -o build/golden-power \
  --markdown build/golden-power/power.md --junit build/golden-power/power.xml || status=$?
cat build/golden-power/power.md
exit $status

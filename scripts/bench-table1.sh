#!/usr/bin/env bash
# The paper's Table 1 on this machine: per-pass GPU time (median) for the preview and final
# graphs on the MRI head, and on the CT head beside the project when it is there.
# Usage: bash scripts/bench-table1.sh [SIZE] [RUNS]   (defaults: 512x512, 3)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-512x512}
runs=${2:-3}
bash scripts/setup.sh >/dev/null
bash scripts/build.sh >/dev/null
for g in graphs/preview.yaml graphs/final.yaml; do
  ./build/app/strata bench "$g" --size "$size" --runs "$runs"
  echo
done
ct=../shared/data/ct/cthead_256x256x113_uint16_be.raw.gz
if [ -f "$ct" ]; then
  for g in scripts/bench/ct_preview.yaml scripts/bench/ct_final.yaml; do
    ./build/app/strata bench "$g" --size "$size" --runs "$runs"
    echo
  done
else
  echo "($ct not found: CT rows skipped)"
fi

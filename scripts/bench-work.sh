#!/usr/bin/env bash
# Full work, measured: the driver's loop limit, each stochastic pass's time as its sample
# count doubles (it must double too: a pass the driver cut short stays flat), and one image of
# the preview stack at 4096² (tiles and chunks well past any single dispatch's budget).
# Usage: bash scripts/bench-work.sh [SIZE] [MAX_COUNT]   (defaults: 64x64, 4096)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-64x64}
max=${2:-4096}
bash scripts/setup.sh >/dev/null
bash scripts/build.sh >/dev/null
./build/app/strata info
echo
# AO up to MAX rays (its steps fixed), IsoBeauty's diffuse samples, Scatter's primaries (16
# secondaries each: up to MAX/16 primaries keeps a pixel's pairs at MAX).
./build/app/strata bench graphs/final.yaml --size "$size" --runs 1 --scaling --only ao \
  --scaling-max "$max"
./build/app/strata bench graphs/final.yaml --size "$size" --runs 1 --scaling --only beauty \
  --scaling-max "$max"
./build/app/strata bench graphs/final.yaml --size "$size" --runs 1 --scaling --only sss \
  --scaling-max "$((max / 16))"
echo
echo "preview.yaml at 4096x4096, one image (one pass):"
./build/app/strata bench graphs/preview.yaml --size 4096x4096 --runs 1 --warmup 0

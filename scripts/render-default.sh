#!/usr/bin/env bash
# Quick start, part one: set up, build, render the default graph (graphs/preview.yaml) to out/ with per-node times.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/app/strata render graphs/preview.yaml -o out --profile

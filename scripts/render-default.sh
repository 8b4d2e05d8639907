#!/usr/bin/env bash
# Quick start, part one: set up, build the strata binary alone (the tests and benches are
# scripts/build.sh's), render the default graph (graphs/preview.yaml) to out/ with per-node times.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target strata
./build/app/strata render graphs/preview.yaml -o out --profile

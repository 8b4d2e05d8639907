#!/usr/bin/env bash
# Re-renders the statistical golden references in tests/golden/ for every graph in graphs/
# (mean and variance of independent estimates, see tests/golden/settings.cmake). Never run
# automatically: review what changed (git status tests/golden) before committing.
# Usage: bash scripts/update-goldens.sh [GRAPH.yaml...]   (default: every graph)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
get() { sed -n "s/set($1 \(.*\))/\1/p" tests/golden/settings.cmake; }
graphs=("$@")
[ ${#graphs[@]} -eq 0 ] && graphs=(graphs/*.yaml)
for g in "${graphs[@]}"; do
  name=$(basename "$g" .yaml)
  rm -rf "tests/golden/$name"
  ./build/app/strata reference "$g" -o "tests/golden/$name" --size "$(get GOLDEN_SIZE)" \
    --seed "$(get GOLDEN_REFERENCE_SEED)" --estimates "$(get GOLDEN_ESTIMATES)"
done
echo "updated tests/golden/ — review with: git status tests/golden"

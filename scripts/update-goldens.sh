#!/usr/bin/env bash
# Regenerates every statistical golden reference in tests/golden/ (after a change that moves
# what the graphs render on purpose): one `strata test --update` over all of them, which
# prints per layer how far each new reference moved from the old one. A graph in graphs/
# without a golden test gets one with default settings first. Never run automatically: review
# what changed (git diff --stat tests/golden; the printed moves) before committing.
# Usage: bash scripts/update-goldens.sh [tests/golden/NAME.golden.yaml ...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
tests=("$@")
if [ ${#tests[@]} -eq 0 ]; then
  for g in graphs/*.yaml; do
    name=$(basename "$g" .yaml)
    settings="tests/golden/$name.golden.yaml"
    if [ ! -f "$settings" ]; then
      cat > "$settings" <<SETTINGS
# Golden test of $g (strata test; references in $name/ beside this file).
strata_test: 1
graph: ../../$g
size: 64x64
estimates: 64
test_estimates: 8
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4
power: 0.9
SETTINGS
      echo "new golden test $settings (default settings: review them, add perturbations)"
    fi
  done
  tests=(tests/golden)
fi
./build/app/strata test "${tests[@]}" --update -o build/golden-update
echo "updated tests/golden/ — review with: git status tests/golden; then bash scripts/golden-power.sh"

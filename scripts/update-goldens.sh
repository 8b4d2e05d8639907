#!/usr/bin/env bash
# Re-renders the golden references in tests/golden/ from every graph in graphs/. Never run
# automatically: review the new images (git diff shows which changed) before committing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
size=$(sed -n 's/set(GOLDEN_SIZE \(.*\))/\1/p' tests/golden/settings.cmake)
seed=$(sed -n 's/set(GOLDEN_SEED \(.*\))/\1/p' tests/golden/settings.cmake)
for g in graphs/*.yaml; do
  name=$(basename "$g" .yaml)
  rm -rf "tests/golden/$name"
  mkdir -p "tests/golden/$name"
  ./build/app/strata render "$g" -o "tests/golden/$name" --size "$size" --seed "$seed"
  rm -f tests/golden/"$name"/*.png   # the EXR holds every layer; PNGs are not compared
done
echo "updated tests/golden/ — review with: git status tests/golden"

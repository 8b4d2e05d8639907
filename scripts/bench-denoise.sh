#!/usr/bin/env bash
# The denoise target (docs/denoising.md): graphs/preview-denoised.yaml after one pass
# against graphs/preview.yaml after 32, side by side in one run per size — composite RMSE in
# linear HDR over the whole image and GPU time of every pass, over several seeds — against the
# preview after 256 accumulation passes. Writes out/denoise/SIZE/{denoise.md,denoise.csv,denoise.png} and
# the reference (reference.exr), which later runs reuse (delete it to render it again).
# Usage: bash scripts/bench-denoise.sh [SIZE...]   (default: 128 512; SEEDS=4)
# On llvmpipe (2 cores) 128² takes ~3 minutes, 512² ~25 (the 256-pass reference alone ~17;
# measured): run it in a quiet window; the time ratio needs a quiet machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
bash scripts/build.sh >/dev/null
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(128 512)
for size in "${sizes[@]}"; do
  dir=out/denoise/$size
  reference=()
  [ -f "$dir/reference.exr" ] && reference=(--reference "$dir/reference.exr")
  ./build/app/strata bench graphs/preview-denoised.yaml --against graphs/preview.yaml \
    --size "${size}x${size}" --seeds "${SEEDS:-4}" --baseline-passes 32 --reference-passes 256 \
    -o "$dir" "${reference[@]}"
  echo
done

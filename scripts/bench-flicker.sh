#!/usr/bin/env bash
# Flicker of graphs/shot-orbit.yaml, measured side by side in one run (docs/shots.md, the
# README's table): over frames 1-FRAMES at SIZE², per layer and for the composite, the
# per-frame RMSE and the temporal-difference RMSE against a reference of REF passes per frame
# whose own noise is taken out (every reference layer carries its variance, the composite's
# propagated by Composite), for
#   - the preview (graphs/preview.yaml's passes in the shot), every frame with its own seed;
#   - the preview with one seed for every frame (--same-seed: noise that sticks to the screen);
#   - the shot's own stack (preview-denoised's passes with MIS, its own filters), every frame on
#     its own;
#   - the same with reuse along the shot (--reuse HISTORY: the shot's default);
#   - the preview accumulated over BASE passes per frame: the bar to reach;
# each over SEEDS seeds (mean ± sd), and the wall time per frame of each.
# Usage: bash scripts/bench-flicker.sh [SIZE] [FRAMES]   (default 128 24; SEEDS=4 REF=256
#   BASE=128 PASSES=1, the shot's passes per frame, and HISTORY, by default its reuse). Writes
#   out/flicker/SIZE/{flicker.md,flicker.csv,means.csv}. Every run is kept with a stamp of
#   what made it (its graph, and the code for the measured rows): a later run measures again
#   what is unchanged and renders again what changed. The reference frames in
#   out/flicker/SIZE/ref are stamped with their graph alone, less its comments, filters (the
#   *_dn nodes) and reuse settings (the reference renders without either): after a change to the
#   estimators' code, delete them to redo.
# At 96² on llvmpipe (2 cores) the reference takes ~21 min, the bar ~11, the rest ~5.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
bash scripts/build.sh >/dev/null
size=${1:-128}
frames=${2:-24}
seeds=${SEEDS:-4}
refPasses=${REF:-256}
basePasses=${BASE:-128}
# The shot's own reuse unless HISTORY says otherwise.
history=${HISTORY:-$(sed -nE 's/^  reuse: \{history: ([0-9]+).*/\1/p' graphs/shot-orbit.yaml)}
if [ -z "$history" ]; then
  echo "bench-flicker: graphs/shot-orbit.yaml has no 'reuse: {history: N' line; set HISTORY" >&2
  exit 1
fi
shotPasses=${PASSES:-1}
out=out/flicker/$size
mkdir -p "$out"
strata=./build/app/strata
range="1-$frames"
common=(--shot --range "$range" --size "${size}x${size}" --no-mp4)

# The shot's graph with the layers every run writes, named alike across the stacks.
layers() {  # $1: the layer inputs (diffuse specular ao scatter), $2: variance true/false
  local v=$2
  read -r d s a c <<<"$1"
  echo "[{input: comp, name: comp, variance: $v}, {input: $d, name: diffuse, variance: $v}, {input: $s, name: specular, variance: $v}, {input: $a, name: ao, variance: $v}, {input: $c, name: scatter, variance: $v}]"
}
# The shot's own stack is preview-denoised's: the preview's graph is that stack with the
# composite fed the noisy layers and the filters left unread (so never run).
plain=(-e 's/{input: diffuse_dn,/{input: beauty.diffuse,/' -e 's/{input: ao_dn,/{input: ao,/'
  -e 's/{input: specular_dn,/{input: beauty.specular,/' -e 's/{input: sss_dn,/{input: sss,/'
  -e 's/comp.layers\[sss_dn\]/comp.layers[sss]/')
graph() {  # $1: file, $2: layers line, then more sed arguments
  local file=$1 line=$2
  shift 2
  sed "$@" -e "s|^    layers: \[diffuse_dn.*|    layers: $line|" -e "s|^    path: shot-orbit.exr|    path: f.exr|" \
    -e "s|^    png: shot-orbit.png|    png: f.png|" graphs/shot-orbit.yaml >"$file"
  # A shot whose lines moved would otherwise measure other layers without a word.
  if ! grep -q "name: scatter" "$file" || { [ $# -gt 0 ] && grep -q "input: diffuse_dn" "$file"; }; then
    echo "bench-flicker: graphs/shot-orbit.yaml no longer has the lines this script rewrites" >&2
    exit 1
  fi
}
# The preview's passes as graphs/preview.yaml has them (the paper's samplers and counts).
previewPasses=()
for n in beauty ao sss; do
  line=$(grep "^  $n: " graphs/preview.yaml)
  previewPasses+=(-e "s|^  $n: .*|$line|")
done
graph "$out/preview.yaml" "$(layers "beauty.diffuse beauty.specular ao sss" false)" "${plain[@]}" \
  "${previewPasses[@]}"
# The reference: the shot's own passes without their filters, but other samplers for the same
# limit (importance sampling for IsoBeauty, the paper's for Scatter, where the shot has MIS;
# each agrees with the preview's limit to 0.1% in every layer's mean): an error the shot's
# estimator made in its reference too would not show.
graph "$out/reference.yaml" "$(layers "beauty.diffuse beauty.specular ao sss" true)" "${plain[@]}" \
  -e '/^  beauty: /s/sampler: mis/sampler: importance/' -e '/^  sss: /s/sampler: mis, //'
graph "$out/denoised.yaml" "$(layers "diffuse_dn specular_dn ao_dn sss_dn" false)"
$strata validate "$out/preview.yaml" "$out/reference.yaml" "$out/denoised.yaml" >/dev/null

# What made a run: the graph file given, and for the measured rows the code that renders it.
codeStamp=$( { git rev-parse HEAD:core HEAD:nodes HEAD:shaders; git diff HEAD -- core nodes shaders; } |
  sha1sum | cut -c1-16)
# Comments and the graph's own reuse line left out: every run names its --reuse, and each
# starts at the shot's first frame, where no warm-up is rendered.
stamp() {  # $1: graph file, $2: its other arguments
  { sed -E -e '/^ *#/d' -e '/^  reuse: /d' "$1"; echo "$2 $codeStamp"; } | sha1sum | cut -c1-16
}
refStamp=$( { sed -E -e '/^ *#/d' -e 's/, view_history: [0-9]+//' -e '/^  [a-z_]+_dn: /d' \
  -e '/^  reuse: /d' "$out/reference.yaml"; echo "$refPasses"; } |
  sha1sum | cut -c1-16)

seconds() {  # wall time of a command, in seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
if [ ! -f "$out/ref/f.$(printf %04d "$frames").exr" ] || [ "$(cat "$out/ref/stamp" 2>/dev/null)" != "$refStamp" ]; then
  echo "reference: $refPasses passes per frame"
  rm -rf "$out/ref"
  # A seed no run below uses: sharing the reference's samples would hide their error.
  seconds $strata render "$out/reference.yaml" "${common[@]}" --reuse 0 --passes "$refPasses" --seed 1000 \
    -o "$out/ref" >"$out/ref.seconds"
  echo "$refStamp" >"$out/ref/stamp"
fi
declare -A label args
label[independent]="preview, a seed per frame"
args[independent]="$out/preview.yaml --reuse 0"
label[fixed]="preview, one seed for every frame"
args[fixed]="$out/preview.yaml --reuse 0 --same-seed"
label[denoised]="the shot's stack, denoised per frame"
args[denoised]="$out/denoised.yaml --reuse 0 --passes $shotPasses"
label[reuse]="denoised, reuse along the shot ($history passes of history)"
args[reuse]="$out/denoised.yaml --reuse $history --passes $shotPasses"
label[base]="preview, $basePasses passes per frame"
args[base]="$out/preview.yaml --reuse 0 --passes $basePasses"
order=(independent fixed denoised reuse base)
echo "config,seed,seconds_per_frame,layer,frame_rmse,temporal_rmse" >"$out/flicker.csv"
echo "config,seed,frame,layer,mean,reference_mean" >"$out/means.csv"
echo "config,layer,frame_rmse_between_two_seeds" >"$out/pairs.csv"
for c in "${order[@]}"; do
  n=$seeds
  [ "$c" = base ] && n=1
  for ((s = 1; s <= n; ++s)); do
    # The shot's rows by their passes per frame, so a run with other PASSES is another run.
    dir="$out/$c/$s"
    case $c in denoised | reuse) dir="$out/$c-p$shotPasses/$s" ;; esac
    mkdir -p "$(dirname "$dir")"
    # A run already made by the same graph and code (its frames and its time) is measured
    # again, not rendered again.
    read -r file rest <<<"${args[$c]}"
    st=$(stamp "$file" "$rest --seed $s")
    if [ ! -f "$dir/seconds" ] || [ "$(cat "$dir/stamp" 2>/dev/null)" != "$st" ]; then
      rm -rf "$dir"
      # shellcheck disable=SC2086
      seconds $strata render ${args[$c]} "${common[@]}" --seed "$s" -o "$dir" >"$dir.seconds"
      mv "$dir.seconds" "$dir/seconds"
      echo "$st" >"$dir/stamp"
    fi
    per=$(echo "$(cat "$dir/seconds") / $frames" | bc -l)
    $strata compare "$dir/f.exr" "$out/ref/f.exr" --sequence --range "$range" |
      awk -v c="$c" -v s="$s" -v p="$per" '$1 ~ /^(comp|diffuse|specular|ao|scatter)$/ && $2 ~ /^[0-9.e+-]+$/ {print c "," s "," p "," $1 "," $2 "," $3}' >>"$out/flicker.csv"
    # Each frame's layer means beside the reference's: a bias shows as a drift of their ratio.
    for ((f = 1; f <= frames; ++f)); do
      F=$(printf %04d "$f")
      # (compare fails on the reference's variance layers, which the run has not: no matter.)
      { $strata compare "$dir/f.$F.exr" "$out/ref/f.$F.exr" || true; } |
        awk -v c="$c" -v s="$s" -v f="$f" '$1 ~ /^(comp|diffuse|specular|ao|scatter)$/ && $6 ~ /^[0-9.e+-]+$/ {print c "," s "," f "," $1 "," $6 "," $7}' >>"$out/means.csv"
    done
    echo "$c seed $s: $(printf %.2f "$per") s per frame"
  done
  # Two seeds' frames differ by their noise alone (2σ² per pixel): against each seed's squared
  # error (bias² + σ²) that leaves the bias, the error no number of seeds averages away.
  for ((s = 1; s < n; ++s)); do
    for ((t = s + 1; t <= n; ++t)); do
      a="$out/$c/$s" b="$out/$c/$t"
      case $c in denoised | reuse) a="$out/$c-p$shotPasses/$s" b="$out/$c-p$shotPasses/$t" ;; esac
      $strata compare "$a/f.exr" "$b/f.exr" --sequence --range "$range" |
        awk -v c="$c" '$1 ~ /^(comp|diffuse|specular|ao|scatter)$/ && $2 ~ /^[0-9.e+-]+$/ {print c "," $1 "," $2}' >>"$out/pairs.csv"
    done
  done
done

# How many frames of warm-up a range needs (a shard, with reuse): the composite's RMSE over the
# range's first two frames (from the middle of the shot) after K frames of history.
mid=$(((frames + 1) / 2))
two="$mid-$((mid + 1))"
echo "warmup,seed,comp_rmse" >"$out/warmup.csv"
for k in 0 1 2 4 8; do
  for ((s = 1; s <= seeds; ++s)); do
    dir="$out/warmup-p$shotPasses/$k/$s"
    $strata render "$out/denoised.yaml" --shot --range "$two" --size "${size}x${size}" --no-mp4 \
      --reuse "$history" --passes "$shotPasses" --warmup "$k" --seed "$s" -o "$dir" >/dev/null
    $strata compare "$dir/f.exr" "$out/ref/f.exr" --sequence --range "$two" |
      awk -v k="$k" -v s="$s" '$1 == "comp" {print k "," s "," $2}' >>"$out/warmup.csv"
  done
done

# The table: mean ± sd over seeds per config and layer; the bias (the root of the seeds' mean
# squared frame RMSE less half the mean squared RMSE between two seeds); and the drift of the
# layer's mean, the largest over frames of |seeds' mean / reference's mean − 1| (the seeds'
# noise averaged out, a bias left; frames where the reference's mean is 0 say nothing).
awk -F, 'NR > 1 { k = $1 SUBSEP $4 SUBSEP $3; a[k] += $5; b[k] += $6; key[$1 SUBSEP $4] = 1 }
  END { for (k in a) { split(k, p, SUBSEP); if (b[k] <= 0) continue
          d = a[k] / b[k] - 1; d = d < 0 ? -d : d; m = p[1] SUBSEP p[2]
          if (!(m in worst) || d > worst[m]) worst[m] = d }
        for (m in worst) { split(m, p, SUBSEP); print p[1] "," p[2] "," worst[m] } }' \
  "$out/means.csv" >"$out/drift.csv"
awk -F, 'NR > 1 { k = $1 SUBSEP $2; n[k]++; d2[k] += $3 * $3 }
  END { for (k in n) { split(k, p, SUBSEP); print p[1] "," p[2] "," d2[k] / n[k] / 2 } }' \
  "$out/pairs.csv" >"$out/noise.csv"
awk -F, -v frames="$frames" -v size="$size" -v ref="$refPasses" '
  FILENAME ~ /drift.csv$/ { drift[$1 SUBSEP $2] = $3; next }
  FILENAME ~ /noise.csv$/ { noise[$1 SUBSEP $2] = $3; next }
  FNR > 1 { k = $1 SUBSEP $4; n[k]++; f[k] += $5; ff[k] += $5 * $5; t[k] += $6; tt[k] += $6 * $6;
           sec[$1] += $3; ns[$1]++; if (!($1 in seen)) { seen[$1] = 1; order[++no] = $1 } }
  function ms(s, ss, m) { mu = s / m; sd = m > 1 ? sqrt((ss - m * mu * mu) / (m - 1)) : 0;
                          return sprintf("%.4f ± %.4f", mu, sd < 0 ? 0 : sd) }
  END {
    printf "Frames 1-%d of graphs/shot-orbit.yaml at %d², against %d passes per frame with the reference noise taken out.\n\n", frames, size, ref
    printf "| render | layer | frame RMSE | of it, bias | temporal-difference RMSE | mean drift | s per frame |\n| --- | --- | ---: | ---: | ---: | ---: | ---: |\n"
    split("comp diffuse specular ao scatter", L, " ")
    for (i = 1; i <= no; ++i) { c = order[i]
      for (j = 1; j <= 5; ++j) { k = c SUBSEP L[j]; if (!(k in n)) continue
        b = k in noise ? sprintf("%.4f", sqrt(ff[k] / n[k] > noise[k] ? ff[k] / n[k] - noise[k] : 0)) : "–"
        printf "| %s | %s | %s | %s | %s | %.1f%% | %.2f |\n", c, L[j], ms(f[k], ff[k], n[k]), b, ms(t[k], tt[k], n[k]), 100 * drift[k], sec[c] / ns[c] } }
  }' "$out/drift.csv" "$out/noise.csv" "$out/flicker.csv" | tee "$out/flicker.md"
awk -F, -v mid="$mid" 'NR > 1 { n[$1]++; f[$1] += $3; if (!($1 in seen)) { seen[$1] = 1; o[++no] = $1 } }
  END { printf "\nWarm-up before a range that starts at frame %d (reuse): the composite RMSE over its first two frames, mean over seeds.\n\n| warm-up frames | frame RMSE |\n| ---: | ---: |\n", mid
        for (i = 1; i <= no; ++i) printf "| %s | %.4f |\n", o[i], f[o[i]] / n[o[i]] }' "$out/warmup.csv" | tee -a "$out/flicker.md"

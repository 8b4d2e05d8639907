#!/usr/bin/env bash
# strata against the peer a user would otherwise pick: VTK 9.1's GPU ray caster (isosurface,
# shaded) from ../shared/peers/, on ch2.nii.gz at 256² and 512², along the same camera path.
# Both run in one batch, interleaved (VTK, strata, VTK, strata, ...), so machine drift hits both.
# Usage: bash scripts/bench-peer.sh [REPS]     (default 3; about two minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
REPS="${1:-3}"
PEERS="$(cd .. && pwd)/shared/peers"
[ -f "$PEERS/vtk_peer.py" ] || { echo "bench-peer: $PEERS/vtk_peer.py not found" >&2; exit 2; }
need=()
for p in python3-vtk9 xvfb xauth mricron-data; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
bash scripts/build.sh >/dev/null
OUT=out/peer
mkdir -p "$OUT"
: > "$OUT/results.jsonl"
export LIBGL_ALWAYS_SOFTWARE=1
# One X server for VTK (Debian's VTK 9.1 has GLX only); strata renders headless through EGL.
xvfb-run -a -s '-screen 0 1024x768x24' bash -c '
  set -e
  for rep in $(seq 1 '"$REPS"'); do
    for size in 256 512; do
      /usr/bin/python3 "'"$PEERS"'/vtk_peer.py" --mode iso --size $size --frames 10 \
        --data /usr/share/mricron/templates/ch2.nii.gz --quiet-vtk \
        --out "'"$OUT"'/vtk_$size.png" | sed -n "s/^RESULT /vtk $size /p" >> "'"$OUT"'/results.jsonl"
      ./build/app/strata bench scripts/bench/peer_iso.yaml --size ${size}x${size} --orbit -2 \
        --frames 10 2>/dev/null | sed -n "s/^RESULT /strata $size /p" >> "'"$OUT"'/results.jsonl"
      echo "rep $rep, ${size}²: done" >&2
    done
  done'
rm -f vtk_peer_vtk.log
/usr/bin/python3 - "$OUT/results.jsonl" <<'PY'
import json, statistics, sys
runs = {}
for line in open(sys.argv[1]):
    who, size, js = line.split(" ", 2)
    runs.setdefault((who, int(size)), []).append(json.loads(js)["median_ms"])
print("| size | VTK 9.1 ms/frame | strata ms/frame | strata / VTK |")
print("| --- | ---: | ---: | ---: |")
for size in (256, 512):
    v = statistics.median(runs[("vtk", size)]); s = statistics.median(runs[("strata", size)])
    print(f"| {size}² | {v:.1f} | {s:.1f} | {s / v:.2f} |")
PY

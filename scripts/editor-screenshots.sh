#!/usr/bin/env bash
# Regenerates the editor screenshots in docs/images/ by playing docs/editor/tour.txt on the
# default graph in a virtual X server. Needs the build (scripts/build.sh) and real data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
xvfb-run -a -s "-screen 0 1600x1000x24" ./build/app/strata edit graphs/preview.yaml \
  --script docs/editor/tour.txt --window 1600x1000

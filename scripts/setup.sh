#!/usr/bin/env bash
# Installs what strata needs on Debian 12, only when something is missing. Uses sudo when not
# root. Safe to run again and again.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libglm-dev libyaml-cpp-dev libyaml-dev libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri zlib1g-dev
  libopenimageio-dev libcli11-dev
  libinsighttoolkit5-dev libgdcm-tools
  libglfw3-dev libimgui-dev xvfb xauth libgl1 libglx-mesa0 fonts-dejavu-core
  gnuplot-nox ffmpeg
  libgtest-dev libbenchmark-dev
  slurmctld slurmd slurm-client munge
  mricron-data blender-data
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"

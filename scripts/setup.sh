#!/bin/bash
# Set up hyflume on Debian 12: install the Debian packages that are missing, configure (Release)
# and build with all cores. Quick when everything is already there.
# usage: scripts/setup.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"

packages=(build-essential cmake ccache pkg-config
          libdeal.ii-dev libeigen3-dev libsuitesparse-dev petsc-dev libhdf5-dev libhdf5-openmpi-dev openmpi-bin
          libcli11-dev nlohmann-json3-dev libpugixml-dev libcsv-dev libgtest-dev libgmock-dev
          python3-numpy python3-matplotlib python3-h5py)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build_dir" -j"$(nproc)"
echo "setup: built $build_dir/app/hyflume"

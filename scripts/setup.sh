#!/usr/bin/env bash
# Installs the Debian packages silt needs, only those that are missing.
# Usage: scripts/setup.sh   (as root, or with sudo available)
set -euo pipefail
packages=(cmake g++ make git pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev
          libgtest-dev libgmock-dev libbenchmark-dev libtinyobjloader-dev clang libclang-rt-14-dev
          libopenvdb-dev libboost-iostreams-dev libtbb-dev libpng-dev povray ffmpeg
          python3 python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest blender)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

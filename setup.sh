#!/usr/bin/env bash
# Installs granular's Debian 12 packages, then configures and builds it in Release into build/.
# Usage: ./setup.sh            (as root, or a user with sudo)
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libhdf5-dev hdf5-tools libceres-dev libgoogle-glog-dev
  libosmesa6-dev libegl-dev libegl1-mesa-dev libgl-dev libgles-dev libpng-dev
  libgtest-dev libgmock-dev libplplot-dev plplot-driver-cairo
  libfreetype-dev fonts-dejavu-core
  libcli11-dev libtomlplusplus-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
  libopenmpi-dev openmpi-bin lammps
  python3-h5py python3-ase python3-numpy
  clang libclang-rt-14-dev libomp-14-dev
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"

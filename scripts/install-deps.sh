#!/usr/bin/env bash
# Installs Catena's build and run dependencies from Debian 12 packages.
# Idempotent and quick when everything is present. Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  trilinos-all-dev libptscotch-dev libscotch-dev
  libeigen3-dev libboost-dev libboost-graph-dev
  libopenmpi-dev openmpi-bin
  libhdf5-openmpi-dev hdf5-tools
  libgtest-dev libgmock-dev
  python3 python3-h5py python3-matplotlib python3-numpy
  # the sanitizer, fuzz and memcheck jobs (docs/reliability.md): clang's
  # ASan/UBSan/libFuzzer runtimes are only recommended by clang, so named
  clang libclang-rt-14-dev valgrind
  # URDF import (Model/Import, catena import)
  liburdfdom-dev
  # catena render: GIF frames (Pillow) and MP4 (ffmpeg)
  python3-pil ffmpeg
  # the XDMF read-back test through ParaView's reader (Debian's python3-vtk9
  # has no XDMF reader); about 80 s and 540 MB
  python3-paraview
)
# --peers: also the engines of the side-by-side benchmark (bench/peers)
if [ "${1:-}" = "--peers" ]; then
  packages+=(libmujoco-dev libsimbody-dev libdart-dev liborocos-kdl-dev libbullet-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

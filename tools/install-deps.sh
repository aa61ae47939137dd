#!/usr/bin/env bash
# Installs the Debian packages ignis needs that are not installed yet (run as root).
# Nothing is downloaded when everything is already there.
set -euo pipefail
packages=(cmake g++ make pkg-config
  libeigen3-dev libp4est-dev petsc-dev libhdf5-openmpi-dev libopenmpi-dev openmpi-bin
  libgtest-dev libbenchmark-dev libtoml11-dev libcli11-dev libfmt-dev
  python3-matplotlib python3-h5py python3-numpy python3-meshio hdf5-tools)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# petsc-dev's post-install prints a harmless 'no alternatives for petsc' (BUILD-NOTES.md).
apt-get install -y -qq --no-install-recommends "${missing[@]}"

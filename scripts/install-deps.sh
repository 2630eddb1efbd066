#!/usr/bin/env bash
# Installs, through apt, exactly the Debian 12 packages granflow needs that are missing.
# Used by both README quick-start commands and by .ci/run. Safe to run repeatedly.
set -euo pipefail

packages=(
  build-essential cmake ccache git pkg-config
  libeigen3-dev          # linear algebra, Levenberg-Marquardt
  libsundials-dev        # ARKODE / CVODE time integration (6.4.1)
  libhdf5-dev            # output files
  catch2                 # tests (v2.13)
  libtomlplusplus-dev    # scene files
  libcli11-dev           # command line
  libgdal-dev            # DEM rasters, release polygons, GeoTIFF/ASCII maps (2-D runs on terrain)
  libopenmpi-dev openmpi-bin   # campaigns under mpirun (optional at build time: GRANFLOW_MPI)
  python3 python3-matplotlib python3-h5py python3-numpy   # figures, python reader
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

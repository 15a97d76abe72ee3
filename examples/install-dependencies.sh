#!/usr/bin/env bash
# Installs the Debian 12 packages LinesOfCurvature builds and tests with (only those missing).
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libinsighttoolkit5-dev libvtk9-dev libgdcm-dev libgdcm-tools dcmtk libdcmtk-dev
  orthanc dicom3tools dcm2niix iproute2 snakemake
  libgtest-dev libgmock-dev libbenchmark-dev libcgal-dev nlohmann-json3-dev
  pybind11-dev python3-dev python3-numpy python3-pydicom
  clang libclang-rt-14-dev xvfb xauth libx11-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

#!/usr/bin/env bash
# Installs the Debian 12 packages orbmaint builds and tests with. Idempotent: does nothing when
# they are all present. Needs root (or sudo) only when something is missing.
set -euo pipefail
packages=(build-essential cmake gfortran hyperfine libeigen3-dev liberfa-dev libsundials-dev libhdf5-dev libhdf5-openmpi-dev libcli11-dev nlohmann-json3-dev catch2
          strace python3-h5py python3-xarray python3-h5netcdf python3-matplotlib python3-erfa
          pybind11-dev python3-pybind11 python3-numpy python3-pytest libopenmpi-dev openmpi-bin openssh-client
          netcdf-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

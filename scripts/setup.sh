#!/usr/bin/env bash
# Installs the Debian 12 packages seisview builds and tests with, when any is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libeigen3-dev libnanoflann-dev libcsv-dev libssl-dev
  libsqlite3-dev libpq-dev postgresql
  libvtk9-dev libvtk9-qt-dev qtbase5-dev libosmesa6-dev libpng-dev xvfb xauth
  python3-segyio segyio-bin python3-numpy r-cran-gstat
  clang-format
  clang libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer and the sanitizers' runtimes are in the latter
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ((${#missing[@]})); then
  echo "seisview: installing ${missing[*]}" >&2
  if [[ $(id -u) -ne 0 ]]; then
    sudo=sudo
  else
    sudo=
  fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

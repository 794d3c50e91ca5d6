#!/usr/bin/env bash
# Installs every Debian package pcdist needs. Idempotent: does nothing when all are present.
# Runs apt-get as root, or through sudo otherwise.
set -euo pipefail

packages=(
  cmake g++ make git pkg-config
  libeigen3-dev libnanoflann-dev libfmt-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev libbenchmark-tools
  gnuplot-nox valgrind libpng-dev liblzf-dev parallel
  libtorch-dev libopenblas0-pthread
  python3 python3-numpy python3-scipy python3-pot
  python3-dev python3-venv python3-setuptools python3-wheel python3-pytest pybind11-dev python3-torch
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs softcut's build and test dependencies from Debian's packages. Idempotent: when every
# package is already installed it changes nothing and needs no network.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev libsundials-dev libopenblas-dev
  libvtk9-dev nlohmann-json3-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  gmsh gnuplot-nox python3
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
else
  echo "install-deps: all ${#packages[@]} packages present"
fi

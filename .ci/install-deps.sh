#!/usr/bin/env bash
# Installs every Debian 12 package sightline needs. Idempotent: packages that
# are already present are skipped by apt; safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libgtest-dev libgmock-dev googletest librapidcheck-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libpng-dev
  clang libclang-rt-14-dev lld
  chromium
  libembree-dev libpolyclipping-dev libgeos-dev librsvg2-bin python3-matplotlib libtinyxml2-dev libcairo2-dev
  libtinyobjloader-dev
  libosmesa6-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

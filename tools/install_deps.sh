#!/usr/bin/env bash
# Installs exactly the Debian bookworm packages quadloop needs that are not yet installed.
# Usage: tools/install_deps.sh            (needs root, or sudo on PATH)
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libmujoco-dev libosmesa6-dev libegl-dev libgl-dev
  libegl-mesa0 libgl1-mesa-dri zlib1g-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  ffmpeg python3-matplotlib python3-numpy
  slurm-wlm munge  # a local one-node Slurm: tools/slurm_localhost.sh, slurm_long_test
)
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# The one place that lists the Debian packages cosmic needs. Idempotent: installs only what is missing.
# Usage: scripts/install-deps.sh   (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libdeal.ii-dev          # deal.II 9.4 (pulls PETSc, p4est, MUMPS, hypre, Open MPI)
  petsc-dev
  libopenmpi-dev openmpi-bin
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libeigen3-dev
  libtbb-dev
  libgtest-dev libbenchmark-dev
  clang-format
  python3-matplotlib python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs what the project needs on Debian 12 (bookworm): compiler, CMake, VTK 9.1, Embree 3.13,
# GLM, GoogleTest and Xvfb for offscreen rendering. Safe to run again; does nothing when all is there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvtk9-dev            # VTK 9.1: the pipeline, readers, VTK's own volume mappers, regression testing
  libembree-dev          # Embree 3.13: the CPU ray-tracing core
  libglm-dev             # GLM: vector math shared by the cores
  libgtest-dev           # GoogleTest: unit tests of the core
  xvfb xauth             # offscreen X server for VTK's OpenGL render windows
  libgl1-mesa-dri        # Mesa's software OpenGL used under Xvfb
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-dependencies: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

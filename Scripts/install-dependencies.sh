#!/usr/bin/env bash
# Installs what the project needs on Debian 12 (bookworm): compiler, CMake, VTK 9.1, Embree 3.13,
# GLM, GoogleTest, Xvfb for offscreen rendering, clang with libFuzzer, and for the Vulkan core the Vulkan loader and
# headers, glslang and the Khronos validation layer. Mesa's lavapipe (the CPU Vulkan driver)
# must be Mesa 23 or newer for ray queries: bookworm has 22.3, so it comes from
# bookworm-backports (Mesa 25). Safe to run again; does nothing when all is there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvtk9-dev            # VTK 9.1: the pipeline, readers, VTK's own volume mappers, regression testing
  python3-vtk9 python3-dev # VTK's Python, against which the mapper is wrapped
  libembree-dev          # Embree 3.13: the CPU ray-tracing core
  libglm-dev             # GLM: vector math shared by the cores
  libgtest-dev           # GoogleTest: unit tests of the core
  xvfb xauth             # offscreen X server for VTK's OpenGL render windows
  libgl1-mesa-dri        # Mesa's software OpenGL used under Xvfb
  libvulkan-dev          # Vulkan loader and headers: the GPU core
  glslang-tools          # glslangValidator: GLSL to SPIR-V at build time
  vulkan-validationlayers # the Khronos validation layer, used by the tests
  clang libclang-rt-14-dev # clang and libFuzzer: the mesh-ingest fuzzer (Scripts/fuzz.sh)
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# lavapipe with ray queries: mesa-vulkan-drivers 23 or newer.
mesa_version=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
need_mesa=1
if [ -n "$mesa_version" ] && dpkg --compare-versions "$mesa_version" ge 23; then need_mesa=0; fi

if [ ${#missing[@]} -eq 0 ] && [ $need_mesa -eq 0 ]; then
  echo "install-dependencies: all packages present"
  exit 0
fi

if [ $need_mesa -eq 1 ] && ! grep -rqs "bookworm-backports" /etc/apt/sources.list /etc/apt/sources.list.d/; then
  echo "install-dependencies: adding the bookworm-backports suite (for Mesa 25's lavapipe)"
  printf 'Types: deb\nURIs: http://deb.debian.org/debian\nSuites: bookworm-backports\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' |
    $SUDO tee /etc/apt/sources.list.d/bookworm-backports.sources >/dev/null
fi
$SUDO apt-get update -q
# ParaView's development files (Scripts/paraview-plugin.sh) conflict with libvtk9-dev and
# python3-vtk9; apt does not resolve that by itself when libvtk9-dev is asked for.
if printf '%s\n' "${missing[@]}" | grep -qx libvtk9-dev; then
  for p in paraview-dev python3-paraview; do
    if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      echo "install-dependencies: removing $p (it conflicts with libvtk9-dev; Scripts/paraview-plugin.sh puts it back)"
      DEBIAN_FRONTEND=noninteractive $SUDO apt-get remove -y -q "$p"
    fi
  done
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-dependencies: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if [ $need_mesa -eq 1 ]; then
  echo "install-dependencies: installing mesa-vulkan-drivers from bookworm-backports"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends \
    -t bookworm-backports mesa-vulkan-drivers
fi

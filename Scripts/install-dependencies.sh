#!/usr/bin/env bash
# Installs what the project needs on Debian 12 (bookworm): compiler, CMake, VTK 9.1 with its
# Python (and numpy, which vtkmodules.util.numpy_support needs), Embree 3.13, GLM, GoogleTest,
# Xvfb for offscreen rendering, clang with libFuzzer, and for the Vulkan core the Vulkan loader
# and headers, glslang and the Khronos validation layer. Mesa's lavapipe (the CPU Vulkan driver)
# must be Mesa 23 or newer for ray queries: bookworm has 22.3, so it comes from
# bookworm-backports (Mesa 25), added from the Debian sources this machine already has.
# Safe to run again; does nothing when all is there. The ParaView plugin's packages are
# installed by Scripts/paraview-plugin.sh; they live beside these, nothing is swapped.
set -euo pipefail
cd "$(dirname "$0")/.."
source Scripts/packages.sh

packages=(
  build-essential cmake ninja-build pkg-config
  libvtk9-dev            # VTK 9.1: the pipeline, readers, VTK's own volume mappers, regression testing
  python3-vtk9 python3-dev # VTK's Python, against which the mapper is wrapped
  python3-numpy          # vtkmodules.util.numpy_support (Testing/Python, Testing/ParaView)
  libembree-dev          # Embree 3.13: the CPU ray-tracing core
  libtbb-dev             # oneTBB: the thread pool of the core (and of Embree)
  libglm-dev             # GLM: vector math shared by the cores
  libgtest-dev           # GoogleTest: unit tests of the core
  xvfb xauth             # offscreen X server for VTK's OpenGL render windows
  libgl1-mesa-dri        # Mesa's software OpenGL used under Xvfb
  libvulkan-dev          # Vulkan loader and headers: the GPU core
  glslang-tools          # glslangValidator: GLSL to SPIR-V at build time
  spirv-tools            # spirv-opt: the SPIR-V optimized at build time (Mapper/core/CMakeLists.txt)
  vulkan-validationlayers # the Khronos validation layer, used by the tests
  clang libclang-rt-14-dev # clang and libFuzzer: the mesh-ingest fuzzer (Scripts/fuzz.sh)
)

# lavapipe with ray queries: mesa-vulkan-drivers 23 or newer.
mesa_version=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
need_mesa=1
if [ -n "$mesa_version" ] && dpkg --compare-versions "$mesa_version" ge 23; then need_mesa=0; fi

if [ -z "$(sq_missing_packages "${packages[@]}")" ] && [ $need_mesa -eq 0 ]; then
  echo "install-dependencies: all packages present"
  exit 0
fi
sq_require_packages install-dependencies "${packages[@]}"
if [ $need_mesa -eq 1 ]; then
  sq_add_backports install-dependencies
  sq_apt_update
  echo "install-dependencies: installing mesa-vulkan-drivers from bookworm-backports"
  DEBIAN_FRONTEND=noninteractive $SQ_SUDO apt-get install -y -q --no-install-recommends \
    -t bookworm-backports mesa-vulkan-drivers
fi

#!/usr/bin/env bash
# Prefixes of spirv-opt -O's pass list applied to one shader, to find on a GPU which passes make
# a driver's result differ (Bench/VULKAN_GPU.md, "2026-12-23 (second session)"):
#   Scripts/spirv-pass-prefixes.sh SHADER.spv OUT_DIR N...
# writes OUT_DIR/pN/<name>.spv with the first N passes of -O (N 0: the shader as glslang wrote
# it); on the GPU, SQ_VULKAN_SHADER_DIR=OUT_DIR/pN makes the Vulkan core load it instead of the
# embedded SPIR-V. SHADER.spv: the build's unoptimized output, e.g.
# build/Mapper/core/shaders/TraversePipeline.rgen.spv.
set -euo pipefail
shader=$1 out=$2
shift 2
name=$(basename "$shader")
# -O's passes, in order, as this spirv-opt runs them (--print-all names each before it runs).
mapfile -t passes < <(spirv-opt -O --print-all --target-env=vulkan1.2 "$shader" -o /dev/null 2>&1 |
  sed -n 's/^; IR before pass //p')
echo "spirv-opt -O runs ${#passes[@]} passes" >&2
for n in "$@"; do
  mkdir -p "$out/p$n"
  flags=()
  for ((i = 0; i < n && i < ${#passes[@]}; i++)); do flags+=("--${passes[$i]}"); done
  spirv-opt "${flags[@]}" --target-env=vulkan1.2 "$shader" -o "$out/p$n/$name"
done

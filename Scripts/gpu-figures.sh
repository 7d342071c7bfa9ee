#!/usr/bin/env bash
# The GPU figures of Bench/VULKAN_GPU.md and Bench/RESULTS.md on a machine with a Vulkan
# ray-tracing GPU, from the core's binaries (a core-only build, -DSQ_BUILD_VTK_MODULE=OFF, is
# enough; the binaries need only libembree3, libtbb and libvulkan):
#   Scripts/gpu-figures.sh BIN_DIR OUT_DIR [MESH.sqmesh ...] [--baseline OLD_SQ_CORE_BENCH]
# BIN_DIR holds sq_hard_case_tests, sq_core_tests and sq-core-bench; the meshes (exported with
# `sq-render MESH.vtu --export-core-mesh MESH.sqmesh`) join the generated 1M-cell tetrahedral
# and mixed meshes. Writes into OUT_DIR: gpu.txt (the device), hard.txt and core.txt (the GPU
# tests: 0 lost rays expected), baseline.txt (with --baseline: the same scenes with an older
# sq-core-bench, e.g. before opaque-first queries, and this one, alternating), readback.txt (the
# float image against RGBA8 read back), paper.txt (the
# paper's Tables 1 and 2 at 1024x1024, both methods, Vulkan).
set -uo pipefail
bin=$1 out=$2; shift 2
meshes=() baseline=""
while [ $# -gt 0 ]; do
  if [ "$1" = --baseline ]; then baseline=$2; shift 2; else meshes+=("$1"); shift; fi
done
mkdir -p "$out"
{ nvidia-smi --query-gpu=name,driver_version --format=csv 2>/dev/null; nproc; "$bin/sq-core-bench" --list-devices; } > "$out/gpu.txt" 2>&1
(time timeout 300 "$bin/sq_hard_case_tests" --gtest_filter='*ulkan*') > "$out/hard.txt" 2>&1
# The core's tests run on every backend the build has (sqtest::backendsHere), Vulkan among them:
# no filter (a name filter on "Vulkan" matches none of them).
(time timeout 300 "$bin/sq_core_tests") > "$out/core.txt" 2>&1
if [ -n "$baseline" ]; then
  for run in 1 2; do
    for bench in "$baseline" "$bin/sq-core-bench"; do
      echo "== $bench, run $run"
      timeout 200 "$bench" "${meshes[@]}" generate:tet:1000000 --size 1024x1024 --frames 5 \
        --backends vulkan --step-factors 0.5,0.125
    done
  done > "$out/baseline.txt" 2>&1
fi
# What the lighter read-back saves: the same scenes with the float image and with RGBA8
# (FinishFrame.comp), alternating.
for run in 1 2; do
  for image in float unorm8; do
    echo "== --image $image, run $run"
    timeout 200 "$bin/sq-core-bench" "${meshes[@]}" generate:tet:1000000 --size 1024x1024 --frames 5 \
      --backends vulkan --step-factors 0.5 --image $image
  done
done > "$out/readback.txt" 2>&1
(time timeout 600 "$bin/sq-core-bench" --paper-table "${meshes[@]}" generate:tet:1000000 generate:mixed:1000000 \
  --size 1024x1024 --frames 3 --backends vulkan --min-steps 0.005,0.05,0.1,0.5,1.0 --out "$out/paper") > "$out/paper.txt" 2>&1
echo "gpu-figures: $(grep -c 'OK \]' "$out/hard.txt") hard cases passed; tables in $out"

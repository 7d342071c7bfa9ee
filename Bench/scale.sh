#!/bin/bash
# The growth of build time, memory and frame time with the mesh size (Bench/RESULTS.md, "Scale"):
# one sq-core-bench process per size, so that each peak resident memory is that mesh's alone.
#   bash Bench/scale.sh [BUILD_DIR] [CELLS...]    (default: build, 1000000 10000000 50000000)
# A 50M-cell tetrahedral mesh needs about 12.5 GB of memory and two minutes on two cores.
set -euo pipefail
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(1000000 10000000 50000000)
bench="$build/bin/sq-core-bench"
[ -x "$bench" ] || { echo "scale.sh: $bench not found (build first: bash Scripts/build.sh)" >&2; exit 1; }
first=1
for cells in "${sizes[@]}"; do
  # The header once, then one row per size.
  "$bench" --scale "generate:tet:$cells" --size 512x512 --frames 1 --backends embree |
    if [ $first -eq 1 ]; then cat; else tail -n 1; fi
  first=0
done

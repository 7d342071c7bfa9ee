#!/usr/bin/env bash
# The GPU-at-scale figures of Bench/VULKAN_GPU.md on a machine with a Vulkan ray-tracing GPU, from
# the core's binaries (sq-core-bench, sq_core_tests, sq_hard_case_tests; they need only libembree3,
# libtbb and libvulkan):
#   Scripts/gpu-scale.sh BIN_DIR OUT_DIR [--baseline OLD_SQ_CORE_BENCH]
# Writes into OUT_DIR, each file as its step ends (a run stopped early keeps what it has):
#   gpu.txt     the device and its buffer limits
#   tests.txt   the hard-case suite on Vulkan (19 expected) and the core's tests, the device-limit
#               tests among them
#   scale.txt   1024 x 1024, the default method beside segment and point query: generated 35M
#               tetrahedra at fixed step 1, 10M at adaptive minimum step 0.5 (the paper's table),
#               100M at fixed step 1 (frame rate, queries per ray, device bytes); for 35M the
#               GPU time of each pass and the pipeline's compiler statistics (--passes)
#   huge.txt    100M tetrahedra at 256 x 256, Vulkan and Embree (queries per ray of each method),
#               and the two figure renders compared (RMSE, largest difference, pixels off by more
#               than 2/255): equal past the 4 GiB of triangle records where the image was wrong
#   baseline.txt  with --baseline, the 35M scene of scale.txt with an older sq-core-bench
set -uo pipefail
bin=$1 out=$2
mkdir -p "$out"
{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv 2>/dev/null; nproc; "$bin/sq-core-bench" --list-devices; } > "$out/gpu.txt" 2>&1
{
  (time timeout 60 "$bin/sq_hard_case_tests" --gtest_filter='*ulkan*') 2>&1 | grep -E "OK \]|FAILED|PASSED|real"
  (time timeout 90 "$bin/sq_core_tests") 2>&1 | grep -E "FAILED|PASSED|real|split:|Failure" | head -40
} > "$out/tests.txt" 2>&1
mkdir -p /tmp/sq-gpu-figures
timeout 200 "$bin/sq-core-bench" --paper-table generate:tet:100000000 --size 256x256 --frames 1 --backends vulkan,embree \
  --min-steps 1.0 --figure-step 1.0 --out /tmp/sq-gpu-figures > "$out/huge.txt" 2>&1
python3 - /tmp/sq-gpu-figures >> "$out/huge.txt" 2>&1 <<'EOF'
# The figure renders of the two backends, compared: PPM (P6, 8 bits) as written by sq-core-bench.
import glob, os, sys
import numpy as np
def ppm(path):
    data = open(path, 'rb').read()
    fields, position = [], 0
    while len(fields) < 4:
        while data[position:position + 1].isspace():
            position += 1
        end = position
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[position:end]); position = end
    width, height = int(fields[1]), int(fields[2])
    return np.frombuffer(data[position + 1:position + 1 + 3 * width * height], np.uint8).reshape(height, width, 3) / 255.0
for gpu in sorted(glob.glob(os.path.join(sys.argv[1], '*vulkan*.ppm'))):
    cpu = gpu.replace('vulkan', 'embree')
    if os.path.exists(cpu):
        a, b = ppm(gpu), ppm(cpu)
        d = np.abs(a - b)
        print('%s: RMSE %.5f, largest %.3f, %.2f%% of pixels off by more than 2/255' % (os.path.basename(gpu),
              np.sqrt(np.mean(d ** 2)), d.max(), 100.0 * np.mean(d.max(axis=2) > 2.0 / 255)))
EOF
{
  timeout 100 "$bin/sq-core-bench" generate:tet:35000000 --size 1024x1024 --frames 6 --backends vulkan --step-factors 1.0 --passes
  timeout 80 "$bin/sq-core-bench" --paper-table generate:tet:10000000 --size 1024x1024 --frames 5 --warm-up 2 --backends vulkan --min-steps 0.5
  timeout 150 "$bin/sq-core-bench" generate:tet:100000000 --size 1024x1024 --frames 3 --backends vulkan --step-factors 1.0
} > "$out/scale.txt" 2>&1
# With --baseline OLD_SQ_CORE_BENCH: the 35M scene of scale.txt again with an older build.
if [ "${3:-}" = --baseline ]; then
  timeout 60 "$4" generate:tet:35000000 --size 1024x1024 --frames 3 --backends vulkan --step-factors 1.0 \
    > "$out/baseline.txt" 2>&1
fi
grep -c "OK \]" "$out/tests.txt" | sed 's/^/gpu-scale: tests passed: /'

#!/usr/bin/env bash
# Fuzzes the mesh ingest (Testing/Fuzz/FuzzCoreMesh.cxx) with libFuzzer for SECONDS (default 60),
# built with clang, AddressSanitizer and UndefinedBehaviorSanitizer in ./build-fuzz. The corpus
# grows in build-fuzz/corpus across runs; an input that crashes is written to build-fuzz/crashes/
# and the run fails: copy it into Testing/Fuzz/regressions/ with the fix, where every build
# replays it. Longer runs: bash Scripts/fuzz.sh 3600. Installs what it needs first
# (Scripts/install-dependencies.sh: nothing when all is there).
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/install-dependencies.sh
seconds="${1:-60}"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSQ_BUILD_VTK_MODULE=OFF -DSQ_ENABLE_VULKAN=OFF -DSQ_BUILD_FUZZERS=ON
cmake --build build-fuzz --parallel --target sq_fuzz_core_mesh sq_fuzz_seeds
mkdir -p build-fuzz/corpus build-fuzz/crashes
build-fuzz/bin/sq_fuzz_seeds build-fuzz/seeds
export ASAN_OPTIONS="allocator_may_return_null=1:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# -rss_limit_mb: a mesh the size of memory is not a bug the fuzzer should report.
build-fuzz/bin/sq_fuzz_core_mesh -max_total_time="$seconds" -rss_limit_mb=4096 -max_len=65536 \
  -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 \
  build-fuzz/corpus build-fuzz/seeds Testing/Fuzz/regressions

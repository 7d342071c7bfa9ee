#!/usr/bin/env bash
# The VTK-free core built with AddressSanitizer and UndefinedBehaviorSanitizer in ./build-sanitize,
# and its tests run there: unit tests, the hard cases on both backends (Vulkan on lavapipe), the
# fuzz seeds and regressions. Extra arguments go to ctest. Installs what it needs first
# (Scripts/install-dependencies.sh: nothing when all is there).
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/install-dependencies.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSQ_BUILD_VTK_MODULE=OFF -DSQ_SANITIZE=address,undefined
cmake --build build-sanitize --parallel
# allocator_may_return_null: a huge allocation is a std::bad_alloc the code handles, not a
# sanitizer abort. The suppressions name leaks inside the Vulkan driver (not ours).
export ASAN_OPTIONS="allocator_may_return_null=1:detect_leaks=1:abort_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/Testing/Sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-sanitize --output-on-failure --timeout 1800 "$@"

#!/usr/bin/env bash
# Configures and builds the project in ./build (Release, Ninja). Extra arguments go to cmake's
# configure step, e.g. -DSQ_ENABLE_VULKAN=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/install-dependencies.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build --parallel

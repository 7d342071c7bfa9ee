#!/usr/bin/env bash
# Every test on a fresh Debian 12 machine: installs the dependencies, builds, runs ctest
# (unit tests of the core, mapper tests in VTK render windows, regression images, sq-render).
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/install-dependencies.sh
bash Scripts/build.sh
xvfb-run -a -s "-screen 0 1280x1024x24" \
  ctest --test-dir build --output-on-failure --timeout 900 "$@"

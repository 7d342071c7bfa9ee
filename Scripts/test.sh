#!/usr/bin/env bash
# Every test on a fresh Debian 12 machine: installs the dependencies, builds, runs ctest (unit
# tests of the core, hard cases, mapper tests in VTK render windows, regression images,
# sq-render), then the core's tests again under AddressSanitizer and UndefinedBehaviorSanitizer
# (Scripts/sanitize.sh) and a bounded fuzzing run of the mesh ingest (Scripts/fuzz.sh,
# $SQ_FUZZ_SECONDS, default 60), then the ParaView plugin's build and tests (Scripts/paraview-plugin.sh:
# pvbatch, pvpython, MPI, client-server; it installs ParaView, which replaces libvtk9-dev, so it
# runs last). Extra arguments go to the first ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/install-dependencies.sh
bash Scripts/build.sh
# --repeat until-pass:3: Xvfb now and then refuses a new client ("bad X server connection",
# VTK 9.1 then aborts in window creation) when many render windows open in a row; a test that
# fails for a real reason fails all three times.
xvfb-run -a -s "-screen 0 1280x1024x24" \
  ctest --test-dir build --output-on-failure --timeout 900 --repeat until-pass:3 "$@"
bash Scripts/sanitize.sh
bash Scripts/fuzz.sh "${SQ_FUZZ_SECONDS:-60}"
bash Scripts/paraview-plugin.sh

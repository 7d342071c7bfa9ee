#!/usr/bin/env bash
# Every test on a fresh Debian 12 machine: installs the dependencies and builds (Scripts/build.sh), runs ctest (unit
# tests of the core, hard cases, mapper tests in VTK render windows, regression images,
# sq-render, the Python module), then the core's tests again under AddressSanitizer and
# UndefinedBehaviorSanitizer (Scripts/sanitize.sh) and a bounded fuzzing run of the mesh ingest
# (Scripts/fuzz.sh, $SQ_FUZZ_SECONDS, default 60), then the ParaView plugin's build and tests
# (Scripts/paraview-plugin.sh: pvbatch, pvpython, MPI, client-server). ParaView is installed
# beside VTK 9.1, nothing is removed: afterwards Scripts/quickstart.sh, a find_package(VTK)
# build and `python3 -c "import vtk"` work as before. Extra arguments go to the first ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/build.sh
# Scripts/xvfb.sh: an X server that does not reset between clients (the cause of VTK's
# "bad X server connection" aborts). run-ctest.py retries only a test that still failed on a
# dropped X connection, and names every retry; any other failure is final.
bash Scripts/xvfb.sh python3 Scripts/run-ctest.py build --output-on-failure --timeout 900 "$@"
bash Scripts/sanitize.sh
bash Scripts/fuzz.sh "${SQ_FUZZ_SECONDS:-60}"
bash Scripts/paraview-plugin.sh

#!/usr/bin/env bash
# The ParaView plugin on Debian 12: installs ParaView 5.11 (paraview, MPI) beside VTK 9.1,
# makes the private prefix with ParaView's development files and Python (Scripts/paraview-sdk.sh:
# Debian's python3-paraview conflicts with python3-vtk9), builds the plugin in build-paraview
# (-DSQ_BUILD_PARAVIEW_PLUGIN=ON: the core and the mapper's VTK module again, against ParaView's
# own VTK) and runs its tests under Xvfb: pvbatch, pvpython, two MPI ranks of pvbatch, pvserver
# with a pvpython client. Nothing is removed: libvtk9-dev and python3-vtk9 stay as they are.
# Extra arguments go to ctest (e.g. --repeat until-fail:20).
set -euo pipefail
cd "$(dirname "$0")/.."
source Scripts/packages.sh
sq_require_packages paraview-plugin mpi-default-bin xvfb xauth ninja-build cmake build-essential
# paraview-sdk.sh installs ParaView itself and what its development files need.
# The prefix is its last line of output.
paraview_sdk=$(bash Scripts/paraview-sdk.sh | tail -n 1)
cmake -S . -B build-paraview -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DSQ_BUILD_PARAVIEW_PLUGIN=ON -DSQ_BUILD_TESTING=ON -DSQ_PARAVIEW_SDK="$paraview_sdk"
cmake --build build-paraview --parallel
bash Scripts/xvfb.sh \
  ctest --test-dir build-paraview --output-on-failure --timeout 300 "$@"
echo "paraview-plugin: the plugin is $(ls build-paraview/lib/paraview-5.11/plugins/SegmentQueryVolume/SegmentQueryVolume.so)"

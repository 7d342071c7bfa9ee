#!/usr/bin/env bash
# The ParaView plugin on Debian 12: installs ParaView 5.11 (paraview-dev, pvbatch, pvpython,
# pvserver, MPI), builds the plugin in build-paraview (-DSQ_BUILD_PARAVIEW_PLUGIN=ON: the core and
# the mapper's VTK module again, against ParaView's own VTK) and runs its tests under Xvfb:
# pvbatch, pvpython, two MPI ranks of pvbatch, pvserver with a pvpython client.
#
# Debian's paraview-dev and libvtk9-dev cannot be installed together (ParaView ships its own VTK
# headers): installing ParaView removes libvtk9-dev, and Scripts/install-dependencies.sh puts it
# back (removing ParaView's development files) the next time the VTK build needs it.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
packages=(paraview paraview-dev python3-paraview python3-dev mpi-default-bin xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "paraview-plugin: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S . -B build-paraview "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DSQ_BUILD_PARAVIEW_PLUGIN=ON -DSQ_BUILD_TESTING=ON
cmake --build build-paraview --parallel
xvfb-run -a -s "-screen 0 1280x1024x24" ctest --test-dir build-paraview --output-on-failure --timeout 300
echo "paraview-plugin: the plugin is $(ls build-paraview/lib/paraview-5.11/plugins/SegmentQueryVolume/SegmentQueryVolume.so)"

#!/usr/bin/env bash
# A private ParaView 5.11 prefix for building and testing the plugin, by default
# build-paraview/paraview-sdk, printed on the last line. Debian's python3-paraview conflicts
# with python3-vtk9 (both install /usr/lib/python3/dist-packages/vtkmodules) and paraview-dev's
# CMake files name python3-paraview's modules, so installing them would take VTK's Python, and
# with it libvtk9-dev, away from the machine. Instead the installed `paraview` package stays
# where it is and the prefix holds:
#   - paraview-dev and python3-paraview of the same version, unpacked (dpkg-deb -x);
#   - a link to every file of the installed paraview package (libraries, tools, share/), so
#     that the CMake package in PREFIX/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11 finds all
#     it names inside the prefix and PREFIX/usr/bin/pvpython, whose RPATH is
#     $ORIGIN/../lib/x86_64-linux-gnu, loads ParaView through the prefix and finds the prefix's
#     Python modules (it looks two folders above libvtkCommonCore-pv5.11).
# Use: PREFIX/usr/bin/pvpython as is; pvbatch, pvserver and paraview with
# PYTHONPATH=PREFIX/usr/lib/python3/dist-packages; cmake -DParaView_DIR=PREFIX/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11.
set -euo pipefail
cd "$(dirname "$0")/.."
source Scripts/packages.sh
prefix=$(realpath -m "${1:-build-paraview/paraview-sdk}")
# paraview-dev's own dependencies, installed (they do not conflict with VTK 9.1). What apt prints
# goes to stderr: callers take the prefix from standard output.
sq_require_packages paraview-sdk paraview libeigen3-dev python3-numpy python3-dev >&2
version=$(dpkg-query -W -f='${Version}' paraview)
stamp="$prefix/.paraview-version"
if [ "$(cat "$stamp" 2>/dev/null)" != "$version" ]; then
  echo "paraview-sdk: unpacking paraview-dev and python3-paraview $version into $prefix" >&2
  rm -rf "$prefix"
  mkdir -p "$prefix/download"
  sq_apt_update >&2
  # apt-get download as root warns that the _apt user cannot write the folder; it still downloads.
  (cd "$prefix/download" &&
     apt-get download -q "paraview-dev=$version" "python3-paraview=$version" >&2)
  for deb in "$prefix"/download/*.deb; do dpkg-deb -x "$deb" "$prefix"; done
  rm -rf "$prefix/download"
  dpkg -L paraview | while read -r f; do
    if [ ! -d "$f" ] && [ ! -e "$prefix$f" ]; then
      mkdir -p "$(dirname "$prefix$f")"
      ln -s "$f" "$prefix$f"
    fi
  done
  echo "$version" > "$stamp"
fi
# The prefix's pvpython must import its own modules (and numpy, which the tests use).
if ! out=$("$prefix/usr/bin/pvpython" -c "import vtkmodules, paraview, numpy; print(vtkmodules.__file__)" 2>&1) ||
   [[ "$out" != *"$prefix"* ]]; then
  echo "paraview-sdk: $prefix/usr/bin/pvpython does not import the prefix's ParaView modules:" >&2
  echo "$out" >&2
  exit 1
fi
echo "$prefix"

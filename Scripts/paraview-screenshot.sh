#!/usr/bin/env bash
# The README's screenshots: ParaView's GUI under Xvfb with the plugin loaded and the Properties
# panel beside the view (Testing/ParaView/GuiScreenshot.py), captured with ImageMagick's
# `import`; xdotool closes the welcome dialog, widens the panel and scrolls it to the "Segment
# Query" group. Builds the plugin first when it is not built (Scripts/paraview-plugin.sh);
# installs imagemagick, xdotool and Qt's SVG support (libqt5svg5: ParaView's toolbar icons are
# SVG; without it they are drawn blank).
#   paraview-screenshot.sh [OUT.png]                   bluntfin_tet as Segment Query Volume
#                                                      (default Documentation/paraview_gui.png)
#   paraview-screenshot.sh --build-progress [OUT.png]  10M tetrahedra (ParaView's Wavelet,
#       tetrahedralized), captured 10 s into the face-structure build, which the progress bar
#       shows (default Documentation/paraview_build_progress.png)
set -euo pipefail
cd "$(dirname "$0")/.."
source Scripts/packages.sh
sq_require_packages paraview-screenshot imagemagick xdotool xvfb xauth libqt5svg5
if [ ! -f build-paraview/lib/paraview-5.11/plugins/SegmentQueryVolume/SegmentQueryVolume.so ]; then
  bash Scripts/paraview-plugin.sh
fi
export SQ_MESH=$PWD/Data/bluntfin_tet.vtu default=Documentation/paraview_gui.png
if [ "${1:-}" = --build-progress ]; then
  export SQ_MESH=wavelet:63 default=Documentation/paraview_build_progress.png
  shift
fi
# The GUI's Python (the script) from the private prefix (Scripts/paraview-sdk.sh).
export PYTHONPATH=$(bash Scripts/paraview-sdk.sh | tail -n 1)/usr/lib/python3/dist-packages
out=$(realpath -m "${1:-$default}")
export SQ_PLUGIN=$PWD/build-paraview/lib/paraview-5.11/plugins/SegmentQueryVolume/SegmentQueryVolume.so
# A fresh settings folder without the welcome dialog.
export HOME=$(mktemp -d)
mkdir -p "$HOME/.config/ParaView"
echo '{ "settings": { "GeneralSettings": { "ShowWelcomeDialog": 0 } } }' > "$HOME/.config/ParaView/ParaView-UserSettings.json"
log=$HOME/paraview.log
# When to capture: bluntfin_tet once it is shown; the 10M-cell grid 10 s after the mapper starts
# its build (its first log line, "rendering with Embree"), about a third of the build here.
if [ "$SQ_MESH" = wavelet:63 ]; then
  wait_for="for i in \$(seq 1 300); do grep -q 'rendering with Embree' '$log' && break; sleep 1; done; sleep 10"
else
  wait_for="sleep 25"
fi
xvfb-run -a -s "-screen 0 1500x1100x24 -noreset" bash -c "
  paraview --script=$PWD/Testing/ParaView/GuiScreenshot.py -geometry 1500x1100+0+0 > '$log' 2>&1 &
  pid=\$!; sleep 20
  xdotool key Escape; sleep 1                                        # the welcome dialog
  xdotool mousemove 294 700 mousedown 1 mousemove 400 700 mousemove 520 700 mouseup 1; sleep 1
  xdotool mousemove 200 900; for i in \$(seq 1 7); do xdotool click 5; done
  $wait_for
  import -window root '$out'; kill \$pid"
echo "paraview-screenshot: wrote $out"

#!/usr/bin/env bash
# The README's screenshot: ParaView's GUI under Xvfb with the plugin loaded, bluntfin_tet shown as
# "Segment Query Volume" and the Properties panel beside it (Testing/ParaView/GuiScreenshot.py),
# captured with ImageMagick's `import`; xdotool closes the welcome dialog, widens the panel and
# scrolls it to the "Segment Query" group. Builds the plugin first when it is not built
# (Scripts/paraview-plugin.sh); installs imagemagick and xdotool. Writes
# Documentation/paraview_gui.png (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
source Scripts/packages.sh
sq_require_packages paraview-screenshot imagemagick xdotool xvfb xauth
if [ ! -f build-paraview/lib/paraview-5.11/plugins/SegmentQueryVolume/SegmentQueryVolume.so ]; then
  bash Scripts/paraview-plugin.sh
fi
# The GUI's Python (the script) from the private prefix (Scripts/paraview-sdk.sh).
export PYTHONPATH=$(bash Scripts/paraview-sdk.sh)/usr/lib/python3/dist-packages
out=$(realpath -m "${1:-Documentation/paraview_gui.png}")
export SQ_PLUGIN=$PWD/build-paraview/lib/paraview-5.11/plugins/SegmentQueryVolume/SegmentQueryVolume.so
export SQ_MESH=$PWD/Data/bluntfin_tet.vtu
# A fresh settings folder without the welcome dialog.
export HOME=$(mktemp -d)
mkdir -p "$HOME/.config/ParaView"
echo '{ "settings": { "GeneralSettings": { "ShowWelcomeDialog": 0 } } }' > "$HOME/.config/ParaView/ParaView-UserSettings.json"
xvfb-run -a -s "-screen 0 1500x1100x24 -noreset" bash -c "
  paraview --script=$PWD/Testing/ParaView/GuiScreenshot.py -geometry 1500x1100+0+0 >/dev/null 2>&1 &
  pid=\$!; sleep 25
  xdotool key Escape; sleep 1                                        # the welcome dialog
  xdotool mousemove 294 700 mousedown 1 mousemove 400 700 mousemove 520 700 mouseup 1; sleep 1
  xdotool mousemove 200 900; for i in \$(seq 1 7); do xdotool click 5; done; sleep 2
  import -window root '$out'; kill \$pid"
echo "paraview-screenshot: wrote $out"

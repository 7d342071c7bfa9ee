#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the dependencies, builds, renders the
# bundled blunt-fin mesh with segment query to bluntfin_tet.png and prints the frame statistics.
set -euo pipefail
cd "$(dirname "$0")/.."
bash Scripts/build.sh
# Scripts/xvfb.sh gives VTK's render window an X display on machines without one.
bash Scripts/xvfb.sh build/bin/sq-render Data/bluntfin_tet.vtu --array Density --azimuth 30 --elevation 20 \
  --out bluntfin_tet.png --stats bluntfin_tet.json --query-image bluntfin_tet_queries.png
echo "wrote bluntfin_tet.png, bluntfin_tet_queries.png and bluntfin_tet.json"

#!/usr/bin/env bash
# VTK's projected tetrahedra (OpenGL) beside our mapper (Vulkan) on the same GPU, the same
# generated meshes, scene and image size (Bench/VULKAN_GPU.md):
#   Scripts/gpu-peer.sh BIN_DIR OUT_DIR [CELLS ...]     (default: 1000000 10000000 35000000)
# BIN_DIR holds sq-generate-mesh and sq-render. DISPLAY must name an X server whose GLX contexts
# draw on the GPU being measured: each VTK row says which OpenGL renderer drew it
# (opengl_renderer), each of ours which Vulkan device. 1024 x 1024, sq-render's scene (VTK's
# ResetCamera view, its transfer function); the frame time is the last of --frames, each frame
# waited for until the device has drawn it. Writes OUT_DIR/peer.txt, a block per mesh as it ends.
set -uo pipefail
bin=$1 out=$2
shift 2
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(1000000 10000000 35000000)
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# sq-render MESH LABEL TIMEOUT [options]: one line of the figures of its statistics.
render() {
  local mesh=$1 label=$2 limit=$3
  shift 3
  local start=$SECONDS
  if timeout "$limit" "$bin/sq-render" "$mesh" --size 1024x1024 --out "$work/$label.png" \
    --stats "$work/$label.json" "$@" > /dev/null 2> "$work/$label.err"; then
    python3 - "$work/$label.json" "$label" $((SECONDS - start)) <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
device = s.get('opengl_renderer') or s.get('device') or s.get('backend')
line = '%-28s frame %.4f s (%.2f fps)' % (sys.argv[2], s['frame_seconds'], 1.0 / s['frame_seconds'])
if s.get('queries_per_ray_mean') is not None:
    line += ', %.2f queries a ray, step %.3g' % (s['queries_per_ray_mean'], s['step'])
if s.get('device_bytes_per_cell'):
    line += ', %.0f device bytes a cell' % s['device_bytes_per_cell']
print(line + ', on %s; the whole run %s s' % (device, sys.argv[3]))
EOF
  else
    echo "$label: failed or past ${limit} s: $(tail -c 300 "$work/$label.err")"
  fi
}

for n in "${cells[@]}"; do
  mesh="$work/tet_$n.vtu"
  {
    "$bin/sq-generate-mesh" "$mesh" --cells "$n"
    render "$mesh" "vtk-projected" 300 --mapper vtk-projected --frames 3
    render "$mesh" "ours, default step" 200 --backend vulkan --frames 5
    render "$mesh" "ours, adaptive min step 0.5" 200 --backend vulkan --min-step 0.5 --frames 5
  } >> "$out/peer.txt" 2>&1
  rm -f "$mesh"
done

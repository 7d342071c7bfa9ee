#!/usr/bin/env bash
# Runs a command with an offscreen X server (Xvfb, 1280x1024, 24 bits) on a free display:
#   bash Scripts/xvfb.sh COMMAND [ARGS...]
# -noreset: by default Xvfb resets itself whenever its last client disconnects, and a client
# that connects during that reset is dropped before its setup is answered: XOpenDisplay returns
# NULL and VTK aborts with "bad X server connection" (xorg/xserver issue 1102). Every VTK or
# ParaView process that opens its first render window after the previous one closed its last
# (the next test, an MPI rank after the other's OpenGL probe, pvserver after its probe) races
# that reset. Measured here: 4 processes opening and closing the display 300 times each, 53 of
# 1200 connections dropped with Xvfb's defaults, none with -noreset.
set -euo pipefail
exec xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" "$@"

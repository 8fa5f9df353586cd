#!/bin/sh
# The desktop app's UI frame rate at 1600x900 under Xvfb (Mesa llvmpipe, no GPU) on the quick preset with the
# sample footage loaded: per view, paused and with the run(s) computing, in one session. Target: >= 30 fps
# with one run computing.
#   bench/gui_fps.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
xvfb-run -a -s "-screen 0 1920x1080x24" "$build/app/cohesim" gui "$here/assets/cases/paper-85C-quick.toml" \
  --footage "$here/assets/footage/synthetic-blob.mp4" --script "$here/bench/gui_fps.script"

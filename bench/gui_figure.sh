#!/bin/sh
# The README's screenshot of the desktop app, under Xvfb: bench/gui_figure.script on the quick preset with the
# sample footage; the PNG lands in OUT_DIR (default runs/gui-figure) as gui.png, with its panels' places.
#   bench/gui_figure.sh [OUT_DIR] [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/runs/gui-figure}
build=${2:-$here/build}
mkdir -p "$out"
cd "$out"
xvfb-run -a -s "-screen 0 1920x1080x24" "$build/app/cohesim" gui "$here/assets/cases/paper-85C-quick.toml" \
  --footage "$here/assets/footage/synthetic-blob.mp4" --script "$here/bench/gui_figure.script"
echo "$out/gui.png"

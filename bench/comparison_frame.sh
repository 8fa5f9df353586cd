#!/usr/bin/env bash
# The time to compose one 1920x1080 comparison frame (`cohesim compare --footage`, app/film/comparison_figure),
# headless on one core: llvmpipe with one rasteriser thread (LP_NUM_THREADS=1), the process pinned to one CPU.
# By default against the tiny liquid case (tests/fixtures/tiny_liquid.hpp, 0.4 s) filmed through a calibrated
# camera; give RUN_DIR and CLIP (with its sidecar calibration) to time another pair, e.g. the main job's
# runs/quick against assets/footage/synthetic-blob.mp4. Prints compare's own line: the figure alone, and the
# whole frame with the run filmed and the frame encoded. Target: the figure ≤ 30 ms.
#
#   bench/comparison_frame.sh [RUN_DIR CLIP] [--build DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$ROOT/build
args=()
while (($#)); do
  case $1 in
    --build) BUILD=$2; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
B=$BUILD/app/cohesim
[[ -x $B ]] || { echo "comparison_frame.sh: no $B (run ./setup.sh)" >&2; exit 1; }
WORK=$ROOT/runs/bench-comparison-frame
mkdir -p "$WORK"
if ((${#args[@]} == 2)); then
  RUN=${args[0]} CLIP=${args[1]}
else
  [[ ${#args[@]} -eq 0 ]] || { echo "usage: $0 [RUN_DIR CLIP] [--build DIR]" >&2; exit 2; }
  RUN=$WORK/run CLIP=$WORK/clip.mp4
  sed -n '/kTinyLiquidToml = R"(/,/^)";/p' "$ROOT/tests/fixtures/tiny_liquid.hpp" | sed '1d;$d' > "$WORK/tiny.toml"
  printf 'mm_per_px = 0.05\nsurface_row = 20\nrelease_time = 0\n' > "$WORK/clip.mp4.calib.toml"
  [[ -f $RUN/summary.json ]] ||
    "$B" run "$WORK/tiny.toml" --set run.duration=0.4 --set output.snapshot_every=0.04 --set output.slice_every=0.04 \
      --quiet --force --out "$RUN" > "$WORK/run.log"
  "$B" render "$RUN" --views front --size 480x540 --plain --fps 25 --calib "$WORK/clip.mp4.calib.toml" \
    --video "$CLIP" --out "$WORK/frames" > "$WORK/render.log"
fi
rm -rf "$WORK/compare"
echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); build $BUILD"
LP_NUM_THREADS=1 OMP_NUM_THREADS=1 taskset -c 0 "$B" compare "$RUN" --footage "$CLIP" --out "$WORK/compare" | tail -1

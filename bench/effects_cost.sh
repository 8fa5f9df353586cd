#!/bin/sh
# The cost of each physical effect against the baseline step: the paper's 85 C quick case (6000 particles,
# 2 mm cells) for 0.05 s of simulated time (10 000 DEM steps, 100 liquid steps) on one thread, each effect at
# its default strength, run right after its own baseline so that the ratio sees the same machine load.
# Measurement effects act on the camera and the reading, never on a step: they are listed as such.
#   bench/effects_cost.sh [BUILD_DIR] [DURATION_S]        (about 10 minutes)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
cohesim=${1:-$here/build}/app/cohesim
duration=${2:-0.05}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case=$here/assets/cases/paper-85C-quick.toml
common="--set run.duration=$duration --set run.threads=1 --set output.snapshot_every=1e9 --set output.slice_every=1e9 --set output.field_every=1e9 --set output.checkpoint_every=1e9 --quiet --force"
wall() {  # the time-stepping wall time of a run (summary.json), s
  grep -o '"wall_time_total_s": [-0-9.eE+]*' "$1/summary.json" | awk '{ print $2 }'
}
run() {  # name, then extra options
  name=$1; shift
  $cohesim run "$case" $common --out "$work/$name" "$@" > "$work/$name.log" 2>&1 || { echo "error: $name failed, see below" >&2; cat "$work/$name.log" >&2; exit 1; }
  wall "$work/$name"
}
run warmup > /dev/null  # the packing into the cache, the binary into memory
printf '%-20s %9s %9s %7s\n' effect "base [s]" "with [s]" ratio
for e in $($cohesim effects | awk 'NR > 1 && $2 == "physics" { print $1 }'); do
  base=$(run base)
  with=$(run "$e" --set "effects.$e.enabled=true")
  echo "$e $base $with" | awk '{ printf "%-20s %9.2f %9.2f %7.3f\n", $1, $2, $3, $3 / $2 }'
done
for e in $($cohesim effects | awk 'NR > 1 && $2 == "camera" { print $1 }'); do
  printf '%-20s %9s %9s %7s\n' "$e" - - "camera"
done

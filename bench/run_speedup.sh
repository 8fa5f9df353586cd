#!/usr/bin/env bash
# Whole runs of two builds side by side: each case is run by the old and the new binary in turn, REPEAT
# times, on the same packing (cached by the first run), and the wall times and their split (summary.json's
# time_split_s) are printed with the ratios old / new. The machine is shared: the ratios are the numbers to
# read, and a run whose neighbour was slowed is visible as a pair out of line.
# Usage: bench/run_speedup.sh OLD_COHESIM [WORK_DIR] [CASE ...]
#   (default cases: assets/cases/paper-85C.toml, the full 5 s, and paper-85C-quick.toml; REPEAT=1)
# Example: bench/run_speedup.sh /tmp/old/cohesim /tmp/speedup assets/cases/paper-85C-quick.toml
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OLD=${1:?usage: bench/run_speedup.sh OLD_COHESIM [WORK_DIR] [CASE ...]}
NEW=${NEW:-$ROOT/build/app/cohesim}
WORK=${2:-$(mktemp -d /tmp/cohesim-speedup.XXXXXX)}
shift $(($# < 2 ? $# : 2))
CASES=("$@")
((${#CASES[@]})) || CASES=("$ROOT/assets/cases/paper-85C.toml" "$ROOT/assets/cases/paper-85C-quick.toml")
REPEAT=${REPEAT:-1}
for b in "$OLD" "$NEW"; do [[ -x $b ]] || { echo "error: $b is not an executable" >&2; exit 2; }; done
mkdir -p "$WORK"

# The parts of a run's wall time, s: total, DEM, liquid step, void fraction, drag to grid, forces on particles.
parts() {
  python3 - "$1" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
t = j.get("time_split_s", {})
print(j["wall_time_s"], *(t.get(k, 0.0) for k in ("dem", "fluid", "void_fraction", "drag_to_grid", "forces_on_particles")))
PY
}

echo "Whole runs, old: $OLD, new: $NEW ($(date -u +%F), $(nproc) cores, REPEAT=$REPEAT)"
for case in "${CASES[@]}"; do
  name=$(basename "$case" .toml)
  declare -a old_t=() new_t=()
  for ((r = 0; r < REPEAT; r++)); do
    for which in old new; do
      bin=$OLD; [[ $which == new ]] && bin=$NEW
      dir=$WORK/$name-$which-$r
      "$bin" run "$case" --out "$dir" --force --quiet >/dev/null
      read -r -a p <<<"$(parts "$dir/summary.json")"
      printf '%s %s run %d: wall %.1f s (DEM %.1f, liquid %.1f, void fraction %.1f, drag to grid %.1f, forces %.1f)\n' \
        "$name" "$which" "$r" "${p[@]}"
      if [[ $which == old ]]; then old_t+=("${p[*]}"); else new_t+=("${p[*]}"); fi
    done
  done
  python3 - "$name" "${#old_t[@]}" "${old_t[@]}" "${new_t[@]}" <<'PY'
import sys
name, n = sys.argv[1], int(sys.argv[2])
rows = [list(map(float, r.split())) for r in sys.argv[3:]]
old, new = rows[:n], rows[n:]
mean = lambda rs, i: sum(r[i] for r in rs) / len(rs)
labels = ["whole run", "DEM", "liquid step", "void fraction", "drag to grid", "forces on particles"]
print(f"| {name} | old (s) | new (s) | old / new |")
print("|---|---|---|---|")
for i, l in enumerate(labels):
    o, w = mean(old, i), mean(new, i)
    print(f"| {l} | {o:.1f} | {w:.1f} | {o / w:.2f}x |" if w > 0 else f"| {l} | {o:.1f} | {w:.1f} | |")
o = sum(mean(old, i) for i in (3, 4, 5)); w = sum(mean(new, i) for i in (3, 4, 5))
if w > 0: print(f"| coupling passes together | {o:.1f} | {w:.1f} | {o / w:.2f}x |")
PY
done
echo "work folder: $WORK"

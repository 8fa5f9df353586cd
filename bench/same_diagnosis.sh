#!/usr/bin/env bash
# Whether two builds diagnose alike: one reading of the tiny withheld check (bench/tiny_withheld.sh's clip
# `time151`: the time origin 0.004 s late, seed 151, its 7 candidates, k 2500:3500:500, 3 seeds, signatures at
# 3000) diagnosed by each build over one run cache, then every number of the two diagnosis.json compared. The
# first build computes the runs (about 6 minutes on one core), the second reads them from the cache.
#
#   bench/same_diagnosis.sh OLD_COHESIM NEW_COHESIM [WORK_DIR]     (default runs/same-diagnosis)
#
# Prints both verdicts and the largest relative difference over all numbers, with where it is; exits 1 when
# the verdicts or the files' shapes differ.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
[[ $# -ge 2 ]] || { echo "usage: $0 OLD_COHESIM NEW_COHESIM [WORK_DIR]" >&2; exit 2; }
OLD=$(realpath "$1") NEW=$(realpath "$2") WORK=${3:-$ROOT/runs/same-diagnosis}
for b in "$OLD" "$NEW"; do [[ -x $b ]] || { echo "error: $b is not an executable" >&2; exit 2; }; done
mkdir -p "$WORK" && cd "$WORK"
sed -n '/kTinyLiquidToml = R"(/,/^)";/p' "$ROOT/tests/fixtures/tiny_liquid.hpp" | sed '1d;$d' > tiny.toml
printf 'mm_per_px = 0.05\nsurface_row = 20\n' > cam.calib.toml
[[ -f clips/time151/footage.mp4 ]] ||
  "$OLD" synth tiny.toml --set 'grid.cells=[10,10,30]' --set run.duration=0.4 --set cohesion.k=3000 --size 480x540 \
    --camera cam.calib.toml --seed 151 --effect time_origin=0.004 --quiet --force --out clips/time151 > synth.log 2>&1
for tag in old new; do
  bin=$OLD; [[ $tag == new ]] && bin=$NEW
  "$bin" diagnose tiny.toml --against clips/time151/footage.mp4 \
    --effects lubrication,camera_scale,drag_closure,added_mass,rolling_resistance,release,time_origin \
    --k 2500:3500:500 --seeds 3 --signature-k 3000 --cache cache --out "d-$tag" > "d-$tag.log" 2>&1 ||
    { echo "error: $bin diagnose failed ($WORK/d-$tag.log)" >&2; exit 1; }
done
python3 - d-old/diagnosis.json d-new/diagnosis.json <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
worst, where, shape = 0.0, "", []
def walk(x, y, path):
    global worst, where
    if isinstance(x, dict):
        if set(x) != set(y): shape.append(f"{path}: keys differ"); return
        for k in x: walk(x[k], y[k], f"{path}.{k}")
    elif isinstance(x, list):
        if len(x) != len(y): shape.append(f"{path}: lengths differ"); return
        for i, (u, v) in enumerate(zip(x, y)): walk(u, v, f"{path}[{i}]")
    elif isinstance(x, (int, float)) and not isinstance(x, bool) and isinstance(y, (int, float)):
        r = abs(x - y) / max(abs(x), abs(y), 1e-300)
        if r > worst: worst, where = r, path
    elif x != y: shape.append(f"{path}: {x!r} against {y!r}")
walk(a, b, "")
print(f"verdicts: {a['verdict']} | {b['verdict']}; largest relative difference {worst:.3g} at {where or '-'}")
for s in shape[:10]: print("differs:", s)
sys.exit(1 if shape or a["verdict"] != b["verdict"] else 0)
PY

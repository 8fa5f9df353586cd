#!/usr/bin/env bash
# Cross-check of cohesim's DEM against LIGGGHTS 3.8 (Debian's liggghts), from the same case files:
#   1. resting overlap of a cohesive pair, sjkr2 at k = 4000/5000/6000 and sjkr at k = 4000 (tolerance 0.5%)
#   2. the paper's 85 °C blob under reduced gravity and linear drag, after 0.1 s: coordination, mean
#      overlap and mean cohesive force per contact (tolerance 3%)
# Usage: bench/peers/liggghts/crosscheck.sh [--pairs-only] [WORK_DIR]
#   (about a minute; prints a Markdown table; exits 1 if any row is out of tolerance. --pairs-only runs
#   part 1 alone, in seconds: the test suite runs it.)
source "$(dirname "$0")/../../common.sh"
PAIRS_ONLY=0
if [[ ${1:-} == --pairs-only ]]; then PAIRS_ONLY=1; shift; fi
WORK=${1:-$(mktemp -d /tmp/cohesim-crosscheck.XXXXXX)}
mkdir -p "$WORK"
fail=0
row() {  # name cohesim liggghts tolerance
  awk -v n="$1" -v a="$2" -v b="$3" -v tol="$4" 'BEGIN {
    d = (a - b) / b; if (d < 0) d = -d; ok = d <= tol ? "yes" : "NO"
    printf "| %s | %.6g | %.6g | %.3f%% | %s |\n", n, a, b, 100 * d, ok; exit (d <= tol ? 0 : 1) }' || fail=1
}

echo "| quantity | cohesim | LIGGGHTS | difference | within tolerance |"
echo "|---|---|---|---|---|"

# 1. A pair touching at 1 nm, at rest, no gravity: cohesion pulls it to its resting overlap.
cat > "$WORK/pair.csv" <<CSV
x_m,y_m,z_m,radius_m
0.029735,0.03,0.1,0.000265
0.030264999999,0.03,0.1,0.000265
CSV
cat > "$WORK/pair.toml" <<TOML
gravity = [0.0, 0.0, 0.0]
[fluid]
enabled = false
[particles]
init = "pair.csv"
[run]
duration = 0.2
[output]
metrics_every = 0.2
snapshot_every = 0.2
checkpoint_every = 0.2
TOML
for spec in sjkr2:4000 sjkr2:5000 sjkr2:6000 sjkr:4000; do
  model=${spec%%:*} k=${spec##*:}
  d="$WORK/pair-$model-$k"
  "$COHESIM" run "$WORK/pair.toml" --set cohesion.model=$model --set cohesion.k=$k --out "$d/cohesim" --force --quiet >/dev/null
  "$COHESIM" liggghts "$WORK/pair.toml" --set cohesion.model=$model --set cohesion.k=$k --out "$d/liggghts" >/dev/null
  (cd "$d/liggghts" && liggghts -in in.liggghts -log log >/dev/null)
  row "resting overlap, $model, k = $k (m)" "$(metrics_at "$d/cohesim/metrics.csv" 0.2 mean_overlap_m)" \
      "$(thermo_last "$d/liggghts/log" 4)" 0.005
done

if ((PAIRS_ONLY)); then exit $fail; fi

# 2. The blob: the same packing in both codes, 0.1 s = 20000 steps at k = 4000.
CASE=$ROOT/assets/cases/paper-85C-dem.toml
d="$WORK/blob"
"$COHESIM" run "$CASE" --set run.duration=0.1 --out "$d/cohesim" --force --quiet >/dev/null
"$COHESIM" liggghts "$CASE" --set run.duration=0.1 --particles "$d/cohesim/initial_particles.csv" \
  --out "$d/liggghts" >/dev/null
(cd "$d/liggghts" && liggghts -in in.liggghts -log log >/dev/null)
k=4000 r=0.000265
coord_l=$(thermo_last "$d/liggghts/log" 3) delta_l=$(thermo_last "$d/liggghts/log" 4)
row "blob at 0.1 s: coordination" "$(metrics_at "$d/cohesim/metrics.csv" 0.1 coordination)" "$coord_l" 0.03
row "blob at 0.1 s: mean overlap (m)" "$(metrics_at "$d/cohesim/metrics.csv" 0.1 mean_overlap_m)" "$delta_l" 0.03
# sjkr2 on equal spheres: F = k 4 pi R* delta with R* = R/2, linear in delta, so the mean force follows the mean overlap.
force_l=$(awk -v k=$k -v r=$r -v d="$delta_l" 'BEGIN { printf "%.10g", k * 4 * 3.141592653589793 * r / 2 * d }')
row "blob at 0.1 s: mean cohesive force (N)" "$(metrics_at "$d/cohesim/metrics.csv" 0.1 mean_cohesive_force_N)" \
    "$force_l" 0.03
echo
echo "work folder: $WORK"
exit $fail

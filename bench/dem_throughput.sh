#!/usr/bin/env bash
# DEM throughput, cohesim against LIGGGHTS 3.8 side by side in one run, on the paper's 85 °C blob:
# 6000 particles, k = 4000, dt = 5e-6 s, 20000 steps (0.1 s), the same packing in both codes.
# 1 and 2 cores: cohesim with run.threads = 1 / 2, LIGGGHTS on 1 / 2 MPI ranks (processors 2 1 1: the
# domain split across the blob; a split along z gives no speed-up). Each configuration runs REPEAT times
# (default 2), alternating the two codes, and the best time of each is kept: this machine is shared.
# Usage: bench/dem_throughput.sh [WORK_DIR]    (about five minutes; prints a Markdown table)
source "$(dirname "$0")/common.sh"
WORK=${1:-$(mktemp -d /tmp/cohesim-bench.XXXXXX)}
REPEAT=${REPEAT:-2}
STEPS=20000
CASE=$ROOT/assets/cases/paper-85C-dem.toml
mkdir -p "$WORK"
QUIET=(--set run.duration=0.1 --set output.metrics_every=0.1 --set output.snapshot_every=0.1
       --set output.checkpoint_every=0.1 --quiet)

# The packing both codes start from (prepared once, cached).
"$COHESIM" run "$CASE" --set run.duration=0.00001 "${QUIET[@]}" --out "$WORK/packing" --force >/dev/null
PACKING=$WORK/packing/initial_particles.csv
for ranks in 1 2; do
  "$COHESIM" liggghts "$CASE" --set run.duration=0.1 --particles "$PACKING" --processors-x "$ranks" \
    --thermo-every $STEPS --out "$WORK/liggghts-$ranks" >/dev/null
done

best() { sort -g | tail -1; }
declare -A rate
for cores in 1 2; do
  c=() l=()
  for ((r = 0; r < REPEAT; r++)); do
    "$COHESIM" run "$CASE" --set run.threads=$cores "${QUIET[@]}" --out "$WORK/cohesim-$cores" --force >/dev/null
    c+=("$(json_number "$WORK/cohesim-$cores/summary.json" particle_steps_per_s)")
    (cd "$WORK/liggghts-$cores" &&
      if [[ $cores == 1 ]]; then liggghts -in in.liggghts -log log >/dev/null
      else mpirun --allow-run-as-root -np $cores liggghts -in in.liggghts -log log >/dev/null; fi)
    l+=("$(awk -v t="$(loop_time "$WORK/liggghts-$cores/log")" -v s=$STEPS 'BEGIN { printf "%.6g", 6000 * s / t }')")
  done
  rate[cohesim-$cores]=$(printf '%s\n' "${c[@]}" | best)
  rate[liggghts-$cores]=$(printf '%s\n' "${l[@]}" | best)
done

echo "DEM throughput, particle-steps/s (6000 particles, 20000 steps, best of $REPEAT; $(date -u +%F), $(nproc) cores)"
echo
echo "| cores | cohesim | LIGGGHTS 3.8 | ratio |"
echo "|---|---|---|---|"
for cores in 1 2; do
  awk -v n=$cores -v a="${rate[cohesim-$cores]}" -v b="${rate[liggghts-$cores]}" \
    'BEGIN { printf "| %d | %.3g | %.3g | %.2fx |\n", n, a, b, a / b }'
done
echo
echo "work folder: $WORK"

#!/usr/bin/env bash
# The paper's 85 °C case against the paper: the simulated centroid velocity u_p (the paper's Fig. 11/13
# quantity), the front velocity read as Table 3 reads it (s/t over 0.2-s intervals), and Table 4's mean
# forces in the quasi-steady phase (1-5 s).
# Usage: bench/paper_comparison.sh RUN_DIR_K4000 [RUN_DIR_K5000]
#   the run directories of `cohesim run assets/cases/paper-85C.toml [--set cohesion.k=5000]` (about 20
#   minutes each here); prints a Markdown table.
set -euo pipefail
[[ $# -ge 1 ]] || { sed -n 2,8p "$0"; exit 2; }
at() {  # metrics.csv column at a time
  awk -F, -v t="$2" -v col="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    { d = $1 - t; if (d < 1e-9 && d > -1e-9) print $c }' "$1/metrics.csv"
}
mean_over() {  # mean of a column over [t0, t1]
  awk -F, -v t0="$2" -v t1="$3" -v col="$4" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    $1 >= t0 - 1e-9 && $1 <= t1 + 1e-9 { s += $c; n++ } END { printf "%.4g", s / n }' "$1/metrics.csv"
}
speed() { awk -v v="$1" 'BEGIN { printf "%.4f", -v }'; }
interval() { awk -v a="$(at "$1" "$(awk -v t="$2" 'BEGIN { print t - 0.2 }')" front_z_m)" -v b="$(at "$1" "$2" front_z_m)" \
  'BEGIN { printf "%.4f", (a - b) / 0.2 }'; }
runs=("$@")
head="| quantity | paper, simulated | paper, measured |"
sep="|---|---|---|"
for r in "${runs[@]}"; do
  k=$(grep -E '^k = ' "$r/case.toml" | awk '{print $3}')
  head+=" cohesim, k = ${k%.0} |"; sep+="---|"
done
echo "$head"; echo "$sep"
declare -A sim=([0.2]="≈ 0.105" [0.8]="0.0806" [1.0]="0.0784 (k = 5000: 0.0833)")
declare -A meas=([0.2]="0.095" [0.4]="0.080" [0.6]="0.085" [0.8]="0.080" [1.0]="0.080")
for t in 0.2 0.4 0.6 0.8 1.0; do
  line="| centroid velocity u_p at $t s (m/s) | ${sim[$t]:-} | |"
  for r in "${runs[@]}"; do line+=" $(speed "$(at "$r" "$t" centroid_vz_m_s)") |"; done
  echo "$line"
done
for t in 0.2 0.4 0.6 0.8 1.0; do
  line="| front velocity, s/t over $(awk -v t=$t 'BEGIN { printf "%.1f", t - 0.2 }')-$t s (m/s) | | ${meas[$t]} (Table 3) |"
  for r in "${runs[@]}"; do line+=" $(interval "$r" "$t") |"; done
  echo "$line"
done
line="| mean hydrodynamic force per particle, 1-5 s (µN) | 0.66 (k = 4000), 0.67 (5000) | weight 0.65 |"
for r in "${runs[@]}"; do line+=" $(awk -v f="$(mean_over "$r" 1 5 mean_hydro_force_N)" 'BEGIN { printf "%.3f", f * 1e6 }') |"; done
echo "$line"
line="| mean cohesive force per contact, 1-5 s (µN) | 2.81 (k = 4000), 7.01 (5000) | |"
for r in "${runs[@]}"; do line+=" $(awk -v f="$(mean_over "$r" 1 5 mean_cohesive_force_N)" 'BEGIN { printf "%.2f", f * 1e6 }') |"; done
echo "$line"
line="| blob width at 1 s (mm) | | |"
for r in "${runs[@]}"; do line+=" $(awk -v w="$(at "$r" 1.0 width_m)" 'BEGIN { printf "%.1f", w * 1e3 }') |"; done
echo "$line"

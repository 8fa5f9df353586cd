#!/usr/bin/env bash
# What moves the blob's speed: the quick 85 °C case (2 mm cells, 1.5 s) with one key changed at a time
# against the defaults. Prints a Markdown table of the centroid velocity u_p (the paper's Fig. 11/13
# quantity), the blob's width and its coordination number. About 3 minutes per variant here.
# Usage: bench/paper_sensitivity.sh [WORK_DIR] ["label|--set k=v --set k=v" ...]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
COHESIM=${COHESIM:-$ROOT/build/app/cohesim}
[[ -x $COHESIM ]] || { echo "error: $COHESIM not built; run ./setup.sh first" >&2; exit 2; }
WORK=${1:-$(mktemp -d /tmp/cohesim-sensitivity.XXXXXX)}
shift || true
variants=("$@")
if [[ ${#variants[@]} -eq 0 ]]; then
  variants=(
    "defaults (k = 4000, Y = 1 MPa, mu = 0.3, e = 0.5)|"
    "k = 5000|--set cohesion.k=5000"
    "k = 6000|--set cohesion.k=6000"
    "Y = 0.5 MPa (pull-off force x4)|--set contact.youngs_modulus=5e5"
    "friction mu = 0.6|--set contact.friction=0.6"
    "rolling friction mu_r = 0.1|--set contact.rolling_friction=0.1"
    "drag every DEM step|--set coupling.drag_every_dem_step=true"
  )
fi
case_file=$ROOT/assets/cases/paper-85C-quick.toml
at() {  # metrics.csv column at a time
  awk -F, -v t="$2" -v col="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    { d = $1 - t; if (d < 1e-9 && d > -1e-9) print $c }' "$1/metrics.csv"
}
rows=()
n=0
for v in "${variants[@]}"; do
  label=${v%%|*}
  read -r -a args <<< "${v#*|}"
  dir=$WORK/variant_$n
  n=$((n + 1))
  if [[ ! -f $dir/summary.json ]] || ! grep -q '"status": "completed"' "$dir/summary.json"; then
    "$COHESIM" run "$case_file" "${args[@]}" --out "$dir" --force --quiet >&2
  fi
  row="| $label |"
  for t in 0.2 0.5 1.0 1.5; do row+=" $(awk -v u="$(at "$dir" $t centroid_vz_m_s)" 'BEGIN { printf "%.4f", -u }') |"; done
  row+=" $(awk -v w="$(at "$dir" 1.0 width_m)" 'BEGIN { printf "%.1f", w * 1e3 }') |"
  row+=" $(awk -v c="$(at "$dir" 1.0 coordination)" 'BEGIN { printf "%.2f", c }') |"
  rows+=("$row")
done
echo "paper-85C-quick, one key changed at a time ($(date -u +%F)); runs in $WORK"
echo
echo "| variant | u_p at 0.2 s (m/s) | 0.5 s | 1.0 s | 1.5 s | width at 1 s (mm) | coordination at 1 s |"
echo "|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"

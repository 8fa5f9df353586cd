# Shared helpers of the benchmark and peer scripts (sourced).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
COHESIM=${COHESIM:-$ROOT/build/app/cohesim}
[[ -x $COHESIM ]] || { echo "error: $COHESIM not built; run ./setup.sh first" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "error: liggghts not installed (apt-get install liggghts)" >&2; exit 2; }

# json_number FILE KEY: a top-level number from a summary.json
json_number() { grep -o "\"$2\": [-0-9.eE+]*" "$1" | head -1 | awk '{print $2}'; }
# metrics_at FILE TIME COLUMN: a metrics.csv value at a time
metrics_at() {
  awk -F, -v t="$2" -v col="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    { if (($1 - t) < 1e-9 && (t - $1) < 1e-9) print $c }' "$1"
}
# thermo_last LOG COLUMN: the last thermo row's value of a column (1-based)
thermo_last() { awk -v c="$2" '/^ *Step/ { on = 1; next } /^Loop time/ { on = 0 } on && NF > 3 { v = $c } END { print v }' "$1"; }
loop_time() { awk '/^Loop time of/ { print $4 }' "$1" | tail -1; }

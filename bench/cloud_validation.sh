#!/usr/bin/env bash
# The outside check of the physical model: the paper's blob without cohesion as a particle cloud in a tall,
# wide tank (assets/cases/cloud-bush2003.toml), against Bush, Thurber & Blanchette (2003): the thermal's
# growth with depth, its deceleration, and the fallout depth. Then bench/cloud_validation.py compares.
#
# Usage: bench/cloud_validation.sh [RUN_DIR]        (default runs/cloud-bush2003)
#   THREADS=N     threads of the run (run.threads; the result does not depend on it)
#   RESULTS=DIR   where the table, the series and the figure go (default bench/results/cloud-bush2003)
# Resumable: an interrupted run continues from its last checkpoint (every simulated second). About 40 minutes
# on one core of the 2-core machine of docs/performance.md beside another run (16 s simulated, 1.1 million cells).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
COHESIM=${COHESIM:-$ROOT/build/app/cohesim}
[[ -x $COHESIM ]] || { echo "error: $COHESIM not built; run ./setup.sh first" >&2; exit 2; }
RUN=${1:-$ROOT/runs/cloud-bush2003}
RESULTS=${RESULTS:-$ROOT/bench/results/cloud-bush2003}
args=()
[[ -z ${THREADS:-} ]] || args+=(--set run.threads=$THREADS)
if [[ -f $RUN/summary.json ]] && grep -q '"status": "completed"' "$RUN/summary.json"; then
  :
elif [[ -f $RUN/checkpoint.bin ]]; then
  echo "$(date -u +%T) resuming $RUN" >&2
  "$COHESIM" run "$ROOT/assets/cases/cloud-bush2003.toml" "${args[@]}" --out "$RUN" --resume --quiet >&2
else
  echo "$(date -u +%T) running $RUN" >&2
  "$COHESIM" run "$ROOT/assets/cases/cloud-bush2003.toml" "${args[@]}" --out "$RUN" --force --quiet >&2
fi
python3 "$ROOT/bench/cloud_validation.py" "$RUN" "$RESULTS"

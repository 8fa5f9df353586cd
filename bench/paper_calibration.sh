#!/usr/bin/env bash
# k re-derived from the paper's experiment (Table 3, 85 °C) at the paper's resolution, with the paper's model
# (as published, no buoyancy) and with the physical one, Table 3 read two ways: as the front's interval
# velocity (assets/paper/table3.csv, this project's reading) and as the centroid velocity
# (table3-read-as-centroid.csv, the paper's own comparison). Then the Young's modulus the pull-off force
# depends on (F ~ k^3/Y*^2), 0.5 / 1 / 2 MPa, on the quick grid; then the diagnoses: the paper's simulated
# velocities (Fig. 13) and Table 3 against the physical case, Table 3 against the as-published case.
# Every run sits in one cache, so the calibrations and the diagnoses share their base runs.
#
# Usage: bench/paper_calibration.sh [WORK_DIR]       (default runs/paper-calibration)
#   K_PHYSICAL="3000:12000:1000"   the physical model's k grid (J/m^3): wide, so that k is not at its end (the
#                                  blob stays compact above about 8000 on the quick grid)
#   K_PUBLISHED="1000:9000:1000"   the as-published model's
#   K_YOUNG="2000:14000:1000"      the Young's-modulus study's (the same pull-off force moves k as Y^(2/3))
#   K_REFINE="8000:9000:250"       the physical model's grid again, finer, where its blob turns from dispersing to
#                                  compact (step refine; set from the calibrate step's runs)
#   SEEDS=2                        packings per k
#   STEPS="calibrate refine young diagnose"  which parts to run
#   DIAGNOSES="fig13-physical table3-physical table3-as-published"  which diagnoses the diagnose step makes
#   WORKERS=2 THREADS=1            runs at a time and threads per run
#   RESULTS=DIR                    where the summary goes (default bench/results/paper-calibration)
# Resumable: finished runs are read from the cache, interrupted ones continue from their checkpoints. About
# 10 minutes per 1-mm run on one core of the 2-core machine of docs/performance.md (1.1 s simulated).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
COHESIM=${COHESIM:-$ROOT/build/app/cohesim}
[[ -x $COHESIM ]] || { echo "error: $COHESIM not built; run ./setup.sh first" >&2; exit 2; }
WORK=${1:-$ROOT/runs/paper-calibration}
K_PHYSICAL=${K_PHYSICAL:-3000:12000:1000}
K_PUBLISHED=${K_PUBLISHED:-1000:9000:1000}
K_YOUNG=${K_YOUNG:-2000:14000:1000}
K_REFINE=${K_REFINE:-8000:9000:250}
SEEDS=${SEEDS:-2}
STEPS=${STEPS:-calibrate refine young diagnose}
DIAGNOSES=${DIAGNOSES:-fig13-physical table3-physical table3-as-published}
WORKERS=${WORKERS:-2}
THREADS=${THREADS:-1}
RESULTS=${RESULTS:-$ROOT/bench/results/paper-calibration}
CASES=$ROOT/assets/cases
PAPER=$ROOT/assets/paper
pool=(--seeds "$SEEDS" --workers "$WORKERS" --threads "$THREADS" --cache "$WORK/cache")
mkdir -p "$WORK"
log() { echo "$(date -u +%T) $*" >&2; }

for step in $STEPS; do
  case $step in
    calibrate)
      for model in physical as-published; do
        if [[ $model == physical ]]; then case_file=$CASES/paper-85C.toml grid=$K_PHYSICAL
        else case_file=$CASES/paper-85C-as-published.toml grid=$K_PUBLISHED; fi
        for reading in front centroid; do
          table=$PAPER/table3.csv
          [[ $reading == centroid ]] && table=$PAPER/table3-read-as-centroid.csv
          log "calibrate $model, Table 3 read as $reading"
          "$COHESIM" calibrate "$case_file" --against "$table" --k "$grid" "${pool[@]}" \
            --out "$WORK/calibrate-$model-$reading"
        done
      done ;;
    refine)
      for reading in front centroid; do
        table=$PAPER/table3.csv
        [[ $reading == centroid ]] && table=$PAPER/table3-read-as-centroid.csv
        log "calibrate physical on the finer grid $K_REFINE, Table 3 read as $reading"
        "$COHESIM" calibrate "$CASES/paper-85C.toml" --against "$table" --k "$K_REFINE" "${pool[@]}" \
          --out "$WORK/calibrate-physical-$reading-fine"
      done ;;
    young)
      for Y in 5e5 1e6 2e6; do
        for reading in front centroid; do
          table=$PAPER/table3.csv
          [[ $reading == centroid ]] && table=$PAPER/table3-read-as-centroid.csv
          log "calibrate physical (2 mm cells), Y = $Y Pa, Table 3 read as $reading"
          "$COHESIM" calibrate "$CASES/paper-85C-quick.toml" --against "$table" --k "$K_YOUNG" "${pool[@]}" \
            --set contact.youngs_modulus=$Y --out "$WORK/young-$Y-$reading"
        done
      done ;;
    diagnose)
      for diagnosis in $DIAGNOSES; do
        case $diagnosis in
          fig13-physical)
            log "diagnose the paper's simulated velocities (Fig. 13) against the physical case"
            "$COHESIM" diagnose "$CASES/paper-85C.toml" --against "$PAPER/fig13-simulated-85C-k4000.csv" --noise 0.005 \
              --effects buoyancy_deficit,added_mass --candidate density:particles.density=953 --k "$K_PHYSICAL" \
              "${pool[@]}" --out "$WORK/diagnose-fig13-physical" ;;
          table3-physical)
            log "diagnose Table 3 against the physical case"
            "$COHESIM" diagnose "$CASES/paper-85C.toml" --against "$PAPER/table3-read-as-centroid.csv" --noise 0.005 \
              --effects buoyancy_deficit,added_mass,drag_closure,release --k "$K_PHYSICAL" "${pool[@]}" \
              --out "$WORK/diagnose-table3-physical" ;;
          table3-as-published)
            log "diagnose Table 3 against the as-published case"
            "$COHESIM" diagnose "$CASES/paper-85C-as-published.toml" --against "$PAPER/table3-read-as-centroid.csv" \
              --noise 0.005 --effects added_mass,drag_closure,release --k "$K_PUBLISHED" "${pool[@]}" \
              --out "$WORK/diagnose-table3-as-published" ;;
          *) echo "error: unknown diagnosis '$diagnosis' (fig13-physical, table3-physical, table3-as-published)" >&2; exit 2 ;;
        esac
      done ;;
    *) echo "error: unknown step '$step' (calibrate, refine, young, diagnose)" >&2; exit 2 ;;
  esac
done
python3 "$ROOT/bench/paper_calibration.py" "$WORK" "$RESULTS"

#!/bin/sh
# Calibration sweep throughput on this machine: the same 4 members of the quick preset (k = 3000..6000, one
# seed, each run 0.4 s: a table whose last time is 0.2 s) computed four ways, each into its own empty cache:
#   1 worker x 1 thread, 1 worker x 2 threads, 2 workers x 1 thread (the local pool), 2 MPI ranks x 1 thread.
# Prints runs per hour for each and the parallel efficiency of the pool and of 2 ranks against 1 x 1.
#   bench/calibrate_throughput.sh [BUILD_DIR]        (about 10 minutes)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
cohesim=${1:-$here/build}/app/cohesim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '# quantity: front_interval\ntime_s,velocity_m_s\n0.2,0.095\n' > "$work/table.csv"
args="calibrate $here/assets/cases/paper-85C-quick.toml --against $work/table.csv --k 3000:6000:1000 --seeds 1"
run() {  # name, then the command's prefix and options
  name=$1; shift
  start=$(date +%s.%N)
  "$@" --cache "$work/cache-$name" --out "$work/out-$name" > "$work/$name.log" 2>&1
  end=$(date +%s.%N)
  echo "$name $start $end" | awk '{ print $1, $3 - $2 }'
}
{
  run serial $cohesim $args --workers 1 --threads 1
  run threads $cohesim $args --workers 1 --threads 2
  run pool $cohesim $args --workers 2 --threads 1
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 run mpi mpirun --oversubscribe -n 2 $cohesim $args --workers 1 --threads 1
} > "$work/times"
awk 'NR == 1 { t1 = $2 } { printf "%-8s %6.1f s for 4 runs  %6.1f runs/hour  efficiency against 1 x 1 on 2 cores: %.2f\n", $1, $2, 4 * 3600 / $2, t1 / (2 * $2) }' "$work/times"

#!/usr/bin/env bash
# The withheld-effect benchmark of `cohesim diagnose`. Synthetic experiments are made by
# `cohesim synth` from the quick preset at k = 9000 J/m^3 with packings the diagnosis never uses (seeds 101 on):
# single effects at realistic strengths, physical and measurement-side, two-effect mixtures, null experiments
# (no effect: only other packings and the reading's noise) and experiments whose cause is outside the
# candidates (the bath 5 C cooler than the case says; particles 1% denser). Each is diagnosed blind: the
# diagnosis reads only the experiment's velocity.csv and the base case, never the truth file beside it. The
# diagnoses share one run cache, so the base ensemble and the effect signatures are computed once (by the
# first) and found by the others. A scoreboard ends it.
#
# Why k = 9000: on the quick grid the blob's fate turns between k = 7000 (it breaks up before 1.0 s) and 9000
# (it stays whole); at 8000 one packing in three is breaking up at 1.0 s. There a small effect can tip the blob
# over, its response is not the linear signature the diagnosis fits, and the experiments would test that
# threshold rather than the diagnosis. 9000 is inside the whole-blob regime and inside the k grid.
#
# The noise the diagnoses assume (--noise, m/s): 0.002 by default, the synthetic camera's reading error. Its
# front is read on 0.4 mm pixels, about 0.12 mm sd after thresholding; v = s/t over 0.2 s differences two of
# them (0.0008 m/s), and the silhouette's front is not the particles' front the runs report, which doubles
# it; velocity.csv rounds to 1 mm/s. Table 3's own reading is taken as 0.005 (calibrate's default): run with
# --noise 0.005 to score the same experiments at the paper's precision. Diagnoses go to DIR/diagnoses-noise<SD>.
#
# --read clip diagnoses each experiment's footage.mp4 instead (its front depth and width at the frames nearest
# every 0.1 s, and the image map), into DIR/diagnoses-clip. The base and signature runs keep a snapshot at
# every frame (0.04 s) to be filmed; a table's runs keep them too, so both readings share one cache's runs.
# --metrics LIST reads other clip metrics (front_depth, width, height, centroid_depth, area, ...), into
# DIR/diagnoses-clip-LIST.
# With --drops 3, `--metrics front_depth,width,height,centroid_depth` is the reading that meets every
# target of the diagnosis benchmark (docs/diagnosis.md).
# --drops N (default 1) makes each experiment N repeated drops, each its own packing (drop q > 1 in
# experiments/NAME.drop<q>, its seed 100 (q - 1) above the first's), all with the same effect, and diagnoses
# them together (`diagnose --against` each): their mean's packing scatter is one drop's over sqrt(N). Into
# DIR/diagnoses-...-drops<N>. Each further drop costs one more synth run per experiment.
# --outside-candidates adds the outside experiments' causes as candidates of the user's own (`diagnose
# --candidate NAME:KEY=VALUE,...`, each the change its experiment was made with): not a blind diagnosis but
# the check of whether these observables could tell such a cause from the library's candidates at all. It
# costs 2 signature runs per cause (the signature seeds), and goes to DIR/diagnoses-...-outside-candidates.
# --first-seed N (default 101) draws the suite again from other packings: experiment i's first drop is seed
# N + i - 1, its drop q that plus 100 (q - 1). Use a fresh --out: the shipped experiments are seeds 101 on.
# --every-frame-until T (with --read clip) reads each clip at every frame up to T s, then every 0.1 s
# (`diagnose --every-frame-until`): the same runs, only more of their frames filmed. Into DIR/diagnoses-...-frames<T>.
#
# --tiny takes the tests' tiny liquid case instead (700 particles, 10 x 10 x 30 cells, 0.4 s; a run is about
# 15 s): k grid 2500:3500:500, signatures at 3000, the true k 3000, clips of 480x540 at 0.05 mm/px read as
# clips. Options after it override it. Cheap enough for hundreds of drawn experiments.
# --draw N --seed S draws the benchmark instead of taking the fixed suite (bench/withheld_draw.py): N
# experiments, each its own true k (uniform over the grid, never on a grid point), its own effect drawn from
# those the reading can see at a strength drawn from the effect's realistic range (`cohesim effects`), nulls
# and outside causes in fixed proportions (--draw-kinds, default effect:0.7,null:0.2,outside:0.1), and its own
# camera (scale, blur, sensor noise, backlight) drawn about the base camera (--camera, default 0.4 mm/px with
# the surface on row 20). Into DIR/draw<S>. A new S is a fresh draw: score a change of the method on a seed
# not looked at before it was fixed. --size passes a frame size to synth (the tiny case's 480x540).
# --draw-power FILE draws each effect at the detectable strength a power table reports (a power.json of
# `cohesim diagnose --power`, or a diagnosis.json) times a factor uniform in --draw-factor LO:HI (default 1:1:
# exactly there, where the effect should be named in 80% of the draws); --draw-fixed-camera gives every drawn
# experiment the middle of the camera ranges, the camera such a power table is made for.
# --draw-own-power makes each drawn effect at the detectable strength of its own experiment instead: first its
# null twin (the same packing, true k, camera and base set, no effect; into DIR/draw<S>/twins) is made and
# diagnosed, then the effect is made at the detectable strength that diagnosis reports for it (the sign drawn),
# the strength the report says is named in 80% of such experiments. An effect its twin calls never detectable
# is left out (listed). The twins are scored as nulls. Needs --draw-power (it picks the effects and signs).
# --base-sets B (default 1) diagnoses experiment i against base set i mod B: base set b's packings are seeds
# 1 + 100 b on (`diagnose --seed-base`), its signatures paired with them. Every experiment diagnosed against
# one base shares that base's own error (the seed mean of a few packings is off the mean of all by about
# 1/sqrt(seeds) of a packing's scatter, the same for every experiment), so a draw's coverage is one draw of that
# error; over B bases it is an average over B of them, what a 90% interval promises. Each set costs the base's
# and the signatures' runs once.
#
#   bench/withheld_effects.sh [--ranks N] [--out DIR] [--cache DIR] [--only NAME,NAME] [--effects LIST] [--stage make|diagnose|all]
#                             [--noise SD] [--read table|clip] [--metrics LIST] [--drops N] [--outside-candidates] [--ship]
#                             [--every-frame-until T] [--first-seed N] [--draw N --seed S [--draw-kinds LIST]]
#                             [--draw-power FILE [--draw-factor LO:HI] [--draw-own-power]] [--draw-fixed-camera] [--base-sets B]
#                             [--camera FILE.calib.toml] [--size WxH] [--tiny]
#                             [--build DIR]
#                             [--case FILE --k GRID --signature-k K --signature-seeds N --k-true K --cells '[X,Y,Z]' --duration T]
#
# Defaults: the quick preset, k grid 6000:11000:1000 with 3 seeds (the true k, 9000, is not next to the
# grid's end: on 6000:10000 the nulls' and several fits' k stopped at 10000), signatures at 9000 from the
# first 2 of them (22 signature runs, not 33: the pairing cancels most of the packing scatter), experiments
# on the preset's own 2 mm grid for 1.0 s (Table 3's times, 0.2 ... 1.0 s), out runs/bench-withheld, cache
# runs/cache (shared with calibrate and the paper's diagnosis). With --ranks N > 1 the diagnoses run under
# `mpirun -n N`. Already made experiments and finished runs are kept: run it again to resume.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build ranks=1 out=$here/runs/bench-withheld cache=$here/runs/cache only="" effects=all stage=all
case_file=$here/assets/cases/paper-85C-quick.toml k_grid=6000:11000:1000 k_sig=9000 sig_seeds=2 k_true=9000 cells="" duration=1.0 noise=0.002 read=table metrics="" outside_candidates=0 drops=1 ship=0 every_frame="" first_seed=101
draw=0 draw_seed="" draw_kinds=effect:0.7,null:0.2,outside:0.1 camera="" size="" tiny=0
draw_power="" draw_factor=1:1 draw_fixed_camera=0 draw_own_power=0 base_sets=1
while (($#)); do
  case $1 in
    --ranks) ranks=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --cache) cache=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --effects) effects=$2; shift 2 ;;
    --stage) stage=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --case) case_file=$2; shift 2 ;;
    --k) k_grid=$2; shift 2 ;;
    --signature-k) k_sig=$2; shift 2 ;;
    --signature-seeds) sig_seeds=$2; shift 2 ;;
    --first-seed) first_seed=$2; shift 2 ;;
    --k-true) k_true=$2; shift 2 ;;
    --cells) cells=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --noise) noise=$2; shift 2 ;;
    --read) read=$2; shift 2 ;;
    --metrics) metrics=$2; shift 2 ;;
    --outside-candidates) outside_candidates=1; shift ;;
    --drops) drops=$2; shift 2 ;;
    --ship) ship=1; shift ;;
    --every-frame-until) every_frame=$2; shift 2 ;;
    --tiny) tiny=1; k_grid=2500:3500:500 k_sig=3000 k_true=3000 cells='[10,10,30]' duration=0.4 read=clip size=480x540; shift ;;
    --draw) draw=$2; shift 2 ;;
    --seed) draw_seed=$2; shift 2 ;;
    --draw-kinds) draw_kinds=$2; shift 2 ;;
    --draw-power) draw_power=$2; shift 2 ;;
    --draw-factor) draw_factor=$2; shift 2 ;;
    --draw-fixed-camera) draw_fixed_camera=1; shift ;;
    --draw-own-power) draw_own_power=1; shift ;;
    --base-sets) base_sets=$2; shift 2 ;;
    --camera) camera=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    *) echo "withheld_effects.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
cohesim=$build/app/cohesim
[[ -x $cohesim ]] || { echo "withheld_effects.sh: no $cohesim (run ./setup.sh)" >&2; exit 1; }
if ((tiny)); then
  # The tests' tiny liquid case (tests/fixtures/tiny_liquid.hpp) and tiny_withheld.sh's camera of 0.05 mm pixels.
  mkdir -p "$out"
  # Written whole and moved into place: draws made side by side into one --out read it while it is rewritten.
  sed -n '/kTinyLiquidToml = R"(/,/^)";/p' "$here/tests/fixtures/tiny_liquid.hpp" | sed '1d;$d' > "$out/tiny.toml.$$"
  grep -q '^name = "tiny"' "$out/tiny.toml.$$" || { rm -f "$out/tiny.toml.$$"; echo "withheld_effects.sh: no tiny case in tests/fixtures/tiny_liquid.hpp" >&2; exit 1; }
  mv "$out/tiny.toml.$$" "$out/tiny.toml"
  [[ $case_file != "$here/assets/cases/paper-85C-quick.toml" ]] || case_file=$out/tiny.toml
  [[ -n $camera ]] || { camera=$out/tiny-camera.calib.toml; printf 'mm_per_px = 0.05\nsurface_row = 20\n' > "$camera.$$"; mv "$camera.$$" "$camera"; }
fi
[[ -n $cells ]] || cells=$(sed -n 's/^cells *= *\(\[[^]]*\]\).*/\1/p' "$case_file" | head -1)

# name | kind (effect: in the candidates; null; outside: not a candidate) | what synth is given
experiments=(
  "release|effect|--effect release=0.05"
  "release-strong|effect|--effect release=0.1"
  "drag-beetstra|effect|--effect drag_closure=1"
  "added-mass|effect|--effect added_mass=0.5"
  "lubrication|effect|--effect lubrication=2.5e-5"
  "rolling|effect|--effect rolling_resistance=0.1"
  "time-late|effect|--effect time_origin=0.04"
  "time-early|effect|--effect time_origin=-0.03"
  "scale-up|effect|--effect camera_scale=0.05"
  "scale-down|effect|--effect camera_scale=-0.04"
  "window|effect|--effect velocity_window=0.1"
  "release+time|effect|--effect release=0.05 --effect time_origin=0.02"
  "null-1|null|"
  "null-2|null|"
  "bath-80C|outside|--set fluid.density=704 --set fluid.viscosity=0.618e-3"
  "denser|outside|--set particles.density=861.5"
)

[[ $read == table || $read == clip ]] || { echo "withheld_effects.sh: --read must be table or clip, not '$read'" >&2; exit 2; }
[[ $draw =~ ^[0-9]+$ ]] || { echo "withheld_effects.sh: --draw must be a whole number, not '$draw'" >&2; exit 2; }
[[ $base_sets =~ ^[1-9]$ ]] || { echo "withheld_effects.sh: --base-sets must be 1 to 9 (seeds 1 + 100 b stay below the experiments' 1000 on), not '$base_sets'" >&2; exit 2; }
[[ -z $camera || -f $camera ]] || { echo "withheld_effects.sh: --camera '$camera': no such file" >&2; exit 2; }
# The base camera the drawn cameras vary about.
base_mm=0.4 base_row=20
if [[ -n $camera ]]; then
  base_mm=$(sed -n 's/^mm_per_px *= *\([0-9.eE+-]*\).*/\1/p' "$camera" | head -1)
  base_row=$(sed -n 's/^surface_row *= *\([0-9]*\).*/\1/p' "$camera" | head -1)
  [[ -n $base_mm && -n $base_row ]] || { echo "withheld_effects.sh: --camera '$camera' gives no mm_per_px and surface_row" >&2; exit 2; }
fi
if ((draw > 0)); then
  [[ $draw_seed =~ ^[1-9][0-9]*$ ]] || { echo "withheld_effects.sh: --draw needs --seed S, a whole number >= 1" >&2; exit 2; }
  ((ship == 0)) || { echo "withheld_effects.sh: a drawn benchmark is not shipped (--ship)" >&2; exit 2; }
  out=$out/draw$draw_seed
  mkdir -p "$out"
  "$cohesim" effects --csv > "$out/effects.csv"
  # The draw is kept: run again, the same experiments are resumed, whatever the registry says by then.
  if [[ -f $out/draw.txt ]] && (($(wc -l < "$out/draw.txt") != draw)); then
    echo "withheld_effects.sh: $out/draw.txt holds a draw of $(wc -l < "$out/draw.txt"), not $draw: use another --out or --seed" >&2; exit 2
  fi
  if [[ ! -f $out/draw.txt ]]; then
    python3 "$here/bench/withheld_draw.py" --n "$draw" --seed "$draw_seed" --effects-csv "$out/effects.csv" \
      --reading "$read" --k-grid "$k_grid" --kinds "$draw_kinds" ${draw_power:+--power "$draw_power" --factor "$draw_factor"} \
      $( ((draw_fixed_camera)) && echo --fixed-camera) > "$out/draw.txt.part"
    mv "$out/draw.txt.part" "$out/draw.txt"
  fi
  mapfile -t experiments < "$out/draw.txt"
elif [[ -n $draw_seed || -n $draw_power ]] || ((draw_fixed_camera || draw_own_power)); then
  echo "withheld_effects.sh: --seed, --draw-power, --draw-own-power and --draw-fixed-camera are a draw's (--draw N --seed S); the fixed suite's packings are --first-seed" >&2; exit 2
fi
diagnoses=$out/diagnoses-noise$noise
[[ $read == clip ]] && diagnoses=$out/diagnoses-clip${metrics:+-${metrics//,/-}}
[[ -z $metrics || $read == clip ]] || { echo "withheld_effects.sh: --metrics is for --read clip (a table gives its velocities)" >&2; exit 2; }
[[ $drops =~ ^[1-9][0-9]*$ ]] || { echo "withheld_effects.sh: --drops must be a whole number >= 1, not '$drops'" >&2; exit 2; }
[[ $first_seed =~ ^[1-9][0-9]*$ ]] || { echo "withheld_effects.sh: --first-seed must be a whole number >= 1, not '$first_seed'" >&2; exit 2; }
if ((draw_own_power)); then
  [[ -n $draw_power ]] || { echo "withheld_effects.sh: --draw-own-power needs --draw-power FILE (it picks the effects and their signs)" >&2; exit 2; }
  ((drops == 1 && outside_candidates == 0)) || { echo "withheld_effects.sh: --draw-own-power is for one drop and the library's candidates" >&2; exit 2; }
  [[ $stage == all ]] || { echo "withheld_effects.sh: --draw-own-power makes and diagnoses in turn (--stage all)" >&2; exit 2; }
fi
((drops > 1)) && diagnoses+=-drops$drops
((base_sets > 1)) && diagnoses+=-bases$base_sets
[[ -z $every_frame || $read == clip ]] || { echo "withheld_effects.sh: --every-frame-until is for --read clip (a table has no frames)" >&2; exit 2; }
[[ -n $every_frame ]] && diagnoses+=-frames$every_frame
user_candidates=()
if ((outside_candidates)); then
  diagnoses+=-outside-candidates
  for row in "${experiments[@]}"; do
    IFS='|' read -r name kind args _ <<<"$row"
    [[ $kind == outside ]] || continue
    changes=${args//--set /}
    user_candidates+=(--candidate "$name:${changes// /,}")
  done
fi
mkdir -p "$out/experiments" "$diagnoses"
# The benchmark's own experiments, shipped in assets/experiments/withheld (each one's footage.mp4, its
# .calib.toml, velocity.csv and NAME.truth.toml, 60-70 kB): taken instead of made again when this run's
# settings are those they were made with (made-with.txt: the case file's hash, k, cells, duration), so that a
# fresh clone starts at the diagnoses (16 synth runs are 45 minutes on 2 cores). --ship copies the made ones
# there, with their settings.
shipped=$here/assets/experiments/withheld
settings="case $(sha256sum < "$case_file" | cut -c1-16) k $k_true cells $cells duration $duration"
# Another draw of the suite (--first-seed other than 101) is never the shipped one.
((first_seed == 101)) || settings+=" first-seed $first_seed"
((draw == 0)) || settings+=" draw $draw_seed"
use_shipped=0
[[ -f $shipped/made-with.txt && $(cat "$shipped/made-with.txt") == "$settings" ]] && use_shipped=1
selected() { [[ -z $only ]] || [[ ",$only," == *",$1,"* ]]; }
drop_name() { if (($2 > 1)); then echo "$1.drop$2"; else echo "$1"; fi; }  # experiment NAME's drop Q

runner=()
if ((ranks > 1)); then
  runner=(mpirun --oversubscribe -n "$ranks")
  ((EUID == 0)) && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # Open MPI refuses root otherwise
fi
# synth_experiment DIR ARGS K SEED OPTICS: one experiment made by cohesim synth into DIR (its log DIR.log), at true
# k K from packing SEED; OPTICS (a drawn camera, `scale=F blur=B ...`) or empty for the base camera.
synth_experiment() {
  local dir=$1 args=$2 k=$3 seed=$4 optics=$5
  local extra=(${size:+--size "$size"})
  [[ -n $camera && -z $optics ]] && extra+=(--camera "$camera")
  if [[ -n $optics ]]; then
    local -A optic=()
    local item
    for item in $optics; do optic[${item%%=*}]=${item#*=}; done
    printf 'mm_per_px = %s\nsurface_row = %s\n' "$(awk -v m="$base_mm" -v f="${optic[scale]}" 'BEGIN { printf "%.6g", m * f }')" \
      "$base_row" > "$dir.camera.calib.toml"
    extra+=(--camera "$dir.camera.calib.toml" --blur "${optic[blur]}" --noise "${optic[noise]}" --gradient "${optic[gradient]}" --vignette "${optic[vignette]}")
  fi
  rm -rf "$dir" "$dir.truth.toml"
  # shellcheck disable=SC2086  # the synth arguments are words
  "$cohesim" synth "$case_file" $args --set "grid.cells=$cells" --set "run.duration=$duration" --set "cohesion.k=$k" \
    "${extra[@]}" --seed "$seed" --quiet --out "$dir" > "$dir.log" 2>&1 ||
    { echo "withheld_effects.sh: synth $(basename "$dir") failed:" >&2; tail -5 "$dir.log" >&2; exit 1; }
}
# diagnose_experiment INTO INDEX DIR...: the blind diagnosis of the experiment(s) DIR... (an experiment's drops)
# into INTO (its log INTO.log), against base set INDEX mod B.
diagnose_experiment() {
  local into=$1 index=$2 dir
  shift 2
  local against=()
  for dir in "$@"; do
    [[ $read == clip ]] && against+=(--against "$dir/footage.mp4") || against+=(--against "$dir/velocity.csv")
  done
  [[ $read == clip ]] && against+=(${metrics:+--metrics "$metrics"} ${every_frame:+--every-frame-until "$every_frame"}) || against+=(--noise "$noise")
  "${runner[@]}" "$cohesim" diagnose "$case_file" "${against[@]}" --effects "$effects" "${user_candidates[@]}" --k "$k_grid" --seeds 3 \
    --signature-k "$k_sig" --signature-seeds "$sig_seeds" --seed-base $((1 + 100 * (index % base_sets))) \
    --cache "$cache" --out "$into" > "$into.log" 2>&1 ||
    { echo "withheld_effects.sh: diagnose $(basename "$into") failed:" >&2; tail -5 "$into.log" >&2; exit 1; }
}

# --draw-own-power: each effect's strength is the detectable strength its null twin's diagnosis reports.
if ((draw_own_power)); then
  twins=$out/twins
  mkdir -p "$twins/experiments" "$twins/diagnoses"
  echo "== the null twins (the same packing, k, camera and base set, no effect), made and diagnosed"
  own=()
  index=-1
  for row in "${experiments[@]}"; do
    IFS='|' read -r name kind args k_row optics packing <<<"$row"
    index=$((index + 1))
    if [[ $kind != effect ]] || ! selected "$name"; then own+=("$row"); continue; fi
    effect=${args#--effect }
    drawn=${effect#*=} effect=${effect%%=*}
    dir=$twins/experiments/$name
    [[ -f $dir/velocity.csv ]] || synth_experiment "$dir" "" "$k_row" "$packing" "$optics"
    [[ -f $twins/diagnoses/$name/diagnosis.json ]] || diagnose_experiment "$twins/diagnoses/$name" "$index" "$dir"
    # The twin's detectable strength for the drawn effect, with the drawn sign; "never" when it has none.
    strength=$(python3 -c '
import json, math, sys
d = json.load(open(sys.argv[1]))
t = next((w.get("detectable") for w in d["which"] if w["effect"] == sys.argv[2]), None)
print("never" if t is None or not math.isfinite(t) or t <= 0 else f"{math.copysign(t, float(sys.argv[3])):.6g}")' \
      "$twins/diagnoses/$name/diagnosis.json" "$effect" "$drawn")
    echo "$name: its twin $(grep -m1 '^verdict' "$twins/diagnoses/$name.log"); $effect detectable from $strength"
    # An effect never detectable in its twin stays in the list (the base sets go by position), not made.
    if [[ $strength == never ]]; then own+=("$name|never|$args|$k_row|$optics|$packing"); continue; fi
    own+=("$name|effect|--effect $effect=$strength|$k_row|$optics|$packing")
  done
  experiments=("${own[@]}")
  twin_rows=()
  for row in "${experiments[@]}"; do
    IFS='|' read -r name kind _ <<<"$row"
    [[ $kind == effect || $kind == never ]] && twin_rows+=("$name|null|")
  done
  echo "== the twins' scoreboard (nulls)"
  python3 "$here/bench/withheld_scoreboard.py" "$twins" "$twins/diagnoses" "${twin_rows[@]}" > "$twins/scoreboard.txt"
  tail -3 "$twins/scoreboard.txt"
fi

if [[ $stage != diagnose ]]; then
  echo "== generating the experiments (cohesim synth, k = $( ((draw > 0)) && echo "drawn, one each" || echo "$k_true"), grid $cells, $duration s)"
  seed=$first_seed
  for row in "${experiments[@]}"; do
    IFS='|' read -r name kind args k_row optics packing <<<"$row"
    s=${packing:-$seed}; seed=$((seed + 1))
    if ! selected "$name" || [[ $kind == never ]]; then continue; fi
    for ((q = 1; q <= drops; q++)); do
      drop=$(drop_name "$name" $q)
      dir=$out/experiments/$drop
      # Made already, with these arguments (a draw's own-power strength is known only once its twin is diagnosed).
      if [[ -f $dir/velocity.csv && $(cat "$out/experiments/$drop.kind" 2>/dev/null) == "$kind|$args" ]]; then echo "$drop: made"; continue; fi
      rm -rf "$dir" "$dir.truth.toml"
      if ((use_shipped)) && [[ -f $shipped/$drop/velocity.csv && -f $shipped/$drop.truth.toml ]]; then
        cp -r "$shipped/$drop" "$dir" && cp "$shipped/$drop.truth.toml" "$dir.truth.toml"
        printf '%s|%s\n' "$kind" "$args" > "$out/experiments/$drop.kind"
        echo "$drop: shipped ($shipped)"
        continue
      fi
      start=$SECONDS
      synth_experiment "$dir" "$args" "${k_row:-$k_true}" "$((s + 100 * (q - 1)))" "$optics"
      printf '%s|%s\n' "$kind" "$args" > "$out/experiments/$drop.kind"
      echo "$drop: made in $((SECONDS - start)) s (seed $((s + 100 * (q - 1))))"
    done
  done
fi

if ((ship)); then
  mkdir -p "$shipped"
  for row in "${experiments[@]}"; do
    IFS='|' read -r name kind args _ <<<"$row"
    selected "$name" || continue
    for ((q = 1; q <= drops; q++)); do
      drop=$(drop_name "$name" $q)
      mkdir -p "$shipped/$drop"
      cp "$out/experiments/$drop"/{footage.mp4,footage.mp4.calib.toml,velocity.csv} "$shipped/$drop/"
      cp "$out/experiments/$drop.truth.toml" "$shipped/$drop.truth.toml"
    done
  done
  echo "$settings" > "$shipped/made-with.txt"
  echo "== shipped the experiments made into $shipped ($(du -sh "$shipped" | cut -f1))"
fi
[[ $stage == make ]] && exit 0
echo "== diagnosing them blind ($ranks rank(s), reading the $read, cache $cache)"
diagnosis_start=$SECONDS
index=-1
for row in "${experiments[@]}"; do
  IFS='|' read -r name kind args _ <<<"$row"
  index=$((index + 1))
  if ! selected "$name" || [[ $kind == never ]]; then continue; fi
  start=$SECONDS
  dirs=()
  for ((q = 1; q <= drops; q++)); do dirs+=("$out/experiments/$(drop_name "$name" $q)"); done
  diagnose_experiment "$diagnoses/$name" "$index" "${dirs[@]}"
  echo "$name: $(grep -m1 '^verdict' "$diagnoses/$name.log") in $((SECONDS - start)) s"
done
echo "diagnosis of the suite: $((SECONDS - diagnosis_start)) s"

echo "== scoreboard"
scored=()
for row in "${experiments[@]}"; do IFS='|' read -r name kind args _ <<<"$row"; scored+=("$name|$kind|$args"); done
own_flag=()
((draw_own_power)) && own_flag=(--own-power)
python3 "$here/bench/withheld_scoreboard.py" "${own_flag[@]}" "$out" "$diagnoses" "${scored[@]}"

#!/usr/bin/env bash
# A withheld-effect check of `cohesim diagnose` on the tiny liquid case (tests/fixtures/tiny_liquid.hpp: 700
# particles, 10 x 10 x 30 cells, 0.4 s): cheap enough for any machine (about 40 minutes cold on 2 cores; a run
# is 15 s), where the quick-preset benchmark (withheld_effects.sh) takes hours. It does not replace that one:
# the tiny blob falls 0.4 s, 10 frames, and its effects are not the paper's. It checks the statistics on the
# real engine, camera and reading:
#   - 20 null clips at k = 3000 from packings the diagnosis never uses (seeds 81-100): each should give
#     `no significant gap`;
#   - 10 clips each of 4 effects near their detectable strengths on these clips (the release 0.006 m/s, the
#     camera scale +1%, Beetstra's drag closure 0.25, the reading's time origin 0.004 s late): how often each
#     is named, and what else is;
#   - 10 clips with two at once (seeds 161-170): the release 0.012 m/s and the time origin 0.008 s late, how
#     often both are named;
#   - 10 clips each of two causes outside the candidates (seeds 171-190): the bath 5 C cooler, the particles 1%
#     denser; each should give `unexplained`, and a name is a false attribution.
# Each clip is diagnosed blind with 7 candidates (lubrication, camera_scale, drag_closure, added_mass,
# rolling_resistance, release, time_origin), k on 2500:3500:500 with 3 seeds, signatures at 3000, three times:
# with the default metrics (front depth, width, height), with the centroid depth too ("centroid"), and with
# the centroid depth and the area too ("more"). Clips, runs (one cache) and diagnoses are
# kept in DIR: run it again to resume, or with another --build to score the same clips with another build.
#
#   bench/tiny_withheld.sh [--out DIR] [--build DIR] [--tag NAME] [--signature-strengths LIST] [--every-frame-until T]
#
# Defaults: out runs/bench-tiny, build build/, tag "current". Diagnoses go to DIR/diagnoses/TAG-CLIP-METRICS.
# --signature-strengths is passed to every diagnosis (physical signatures run at those fractions of each
# effect's default strength: 15 more runs per fraction). --every-frame-until is passed to every diagnosis (the
# clip read at every frame up to T s, not only at each 0.1 s: only filming, no runs).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$here/runs/bench-tiny build=$here/build tag=current strengths="" every_frame=""
while (($#)); do
  case $1 in
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --tag) tag=$2; shift 2 ;;
    --signature-strengths) strengths=$2; shift 2 ;;
    --every-frame-until) every_frame=$2; shift 2 ;;
    *) echo "error: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
cohesim=$build/app/cohesim
[[ -x $cohesim ]] || { echo "error: $cohesim not built; run ./setup.sh first" >&2; exit 2; }
mkdir -p "$out/clips" "$out/diagnoses"
cd "$out"
# The tiny liquid case of the tests (the TOML of tests/fixtures/tiny_liquid.hpp, read from it), and a camera of
# 0.05 mm pixels.
sed -n '/kTinyLiquidToml = R"(/,/^)";/p' "$here/tests/fixtures/tiny_liquid.hpp" | sed '1d;$d' > tiny.toml
grep -q '^name = "tiny"' tiny.toml || { echo "error: no tiny case in tests/fixtures/tiny_liquid.hpp" >&2; exit 1; }
printf 'mm_per_px = 0.05\nsurface_row = 20\n' > cam.calib.toml
candidates=lubrication,camera_scale,drag_closure,added_mass,rolling_resistance,release,time_origin
clip() {  # clip NAME SEED [--effect ...]
  local name=$1 seed=$2
  shift 2
  if [[ ! -f clips/$name/footage.mp4 ]]; then
    "$cohesim" synth tiny.toml --set 'grid.cells=[10,10,30]' --set run.duration=0.4 --set cohesion.k=3000 --size 480x540 \
      --camera cam.calib.toml --seed "$seed" "$@" --quiet --force --out "clips/$name" > "clips/$name.log" 2>&1 ||
      { echo "error: making $name failed (clips/$name.log)" >&2; exit 1; }
  fi
  for metrics in default centroid more; do
    local d=diagnoses/$tag-$name-$metrics extra=()
    [[ $metrics == centroid ]] && extra=(--metrics front_depth,width,height,centroid_depth)
    [[ $metrics == more ]] && extra=(--metrics front_depth,width,height,centroid_depth,area)
    [[ -n $strengths ]] && extra+=(--signature-strengths "$strengths")
    [[ -n $every_frame ]] && extra+=(--every-frame-until "$every_frame")
    [[ -f $d/diagnosis.json ]] && continue
    "$cohesim" diagnose tiny.toml --against "clips/$name/footage.mp4" --effects $candidates --k 2500:3500:500 --seeds 3 \
      --signature-k 3000 --cache cache "${extra[@]}" --out "$d" > "$d.log" 2>&1 || { echo "error: diagnosing $name failed ($d.log)" >&2; exit 1; }
    echo "$name $metrics: $(grep '^verdict:' "$d.log")"
  done
}
for s in $(seq 81 100); do clip "null$s" "$s"; done
release=0.006 scale=0.01 drag=0.25 time=0.004  # the strengths withheld, near the clips' detectable ones
for s in $(seq 121 130); do clip "release$s" "$s" --effect release=$release; done
for s in $(seq 131 140); do clip "scale$s" "$s" --effect camera_scale=$scale; done
for s in $(seq 141 150); do clip "drag$s" "$s" --effect drag_closure=$drag; done
for s in $(seq 151 160); do clip "time$s" "$s" --effect time_origin=$time; done
# Two at once: the release and the time origin together, each at twice the strength above.
both_release=0.012 both_time=0.008
for s in $(seq 161 170); do clip "both$s" "$s" --effect release=$both_release --effect time_origin=$both_time; done
# Causes outside the candidates, as the quick benchmark's: the bath 5 C cooler than the case says
# (dodecane at 80 C), and the particles 1% denser. Right is `unexplained`.
for s in $(seq 171 180); do clip "bath$s" "$s" --set fluid.density=704 --set fluid.viscosity=0.618e-3; done
for s in $(seq 181 190); do clip "denser$s" "$s" --set particles.density=861.5; done

# The tally: per group and metric set, the verdicts' counts, and each group's mean detectable strength of its
# own effect (from its clips' diagnoses), and how many of the right names' intervals hold the strength withheld.
python3 - "$tag" $release $scale $drag $time $both_release $both_time <<'EOF'
import collections, glob, json, os, sys
tag = sys.argv[1]
truth = {"null": "no significant gap", "release": "release", "scale": "camera_scale", "drag": "drag_closure", "time": "time_origin",
         "bath": "unexplained", "denser": "unexplained"}
own = {group: truth[group] for group in ("release", "scale", "drag", "time")}
strength = dict(zip(own, map(float, sys.argv[2:6])))  # what each group's clips were made with
print(f"\ntiny-case withheld-effect check ({tag}):")
print(f"{'clips':<8} {'metrics':<8} {'right':>6} {'covered':>8} {'quiet':>6} {'unexpl.':>8}  other names; mean detectable of the effect")
for group in truth:
    for metrics in ("default", "centroid", "more"):
        counts, names, detectable, covered = collections.Counter(), collections.Counter(), [], 0
        for f in sorted(glob.glob(f"diagnoses/{tag}-{group}[0-9]*-{metrics}/diagnosis.json")):
            d = json.load(open(f))
            v = d["verdict"]
            counts["right" if v == truth[group] else "quiet" if v == "no significant gap" else "unexplained" if v == "unexplained" else "other"] += 1
            if v not in (truth[group], "no significant gap", "unexplained"):
                names[v] += 1
            for w in d["which"]:
                if w["effect"] == own.get(group) and w.get("detectable") is not None:
                    detectable.append(w["detectable"])
                if w["effect"] == own.get(group) and v == own[group]:  # named right: its interval holds the truth?
                    covered += w["interval"][0] <= strength[group] <= w["interval"][1]
        n = sum(counts.values())
        if not n:
            continue
        det = f"; {sum(detectable) / len(detectable):.3g}" if detectable else ""
        cov = f"{covered}/{counts['right']}" if group in own else ""
        print(f"{group:<8} {metrics:<8} {counts['right']:>3}/{n:<2} {cov:>8} {counts['quiet']:>6} {counts['unexplained']:>8}  "
              f"{', '.join(f'{k} {c}' for k, c in names.most_common()) or '-'}{det}")
# Two at once: right when both are named (diagnosis.json's mixture, either order), covered when both intervals
# hold their strengths; one of the two alone is listed with the other names.
pair = {"release": float(sys.argv[6]), "time_origin": float(sys.argv[7])}
for metrics in ("default", "centroid", "more"):
    counts, names, covered = collections.Counter(), collections.Counter(), 0
    for f in sorted(glob.glob(f"diagnoses/{tag}-both[0-9]*-{metrics}/diagnosis.json")):
        d = json.load(open(f))
        v, m = d["verdict"], d.get("mixture")
        both = m is not None and v == " + ".join(m["effects"]) and set(m["effects"]) == set(pair)
        counts["right" if both else "quiet" if v == "no significant gap" else "unexplained" if v == "unexplained" else "other"] += 1
        if both:
            covered += all(i[0] <= pair[e] <= i[1] for e, i in zip(m["effects"], m["interval"]))
        elif v not in ("no significant gap", "unexplained"):
            names[v] += 1
    n = sum(counts.values())
    if n:
        cov = f"{covered}/{counts['right']}"
        print(f"{'both':<8} {metrics:<8} {counts['right']:>3}/{n:<2} {cov:>8} {counts['quiet']:>6} {counts['unexplained']:>8}  "
              f"{', '.join(f'{k} {c}' for k, c in names.most_common()) or '-'}")
EOF

#!/usr/bin/env python3
"""Draws a withheld-effect benchmark instead of choosing it (bench/withheld_effects.sh --draw N --seed S).

  withheld_draw.py --n N --seed S --effects-csv FILE --reading table|clip --k-grid FIRST:LAST:STEP
                   [--kinds effect:0.7,null:0.2,outside:0.1] [--first-packing P]
                   [--power FILE [--factor LO:HI]] [--fixed-camera]

Prints one experiment a line, `name|kind|synth arguments|true k|camera|packing seed`, for withheld_effects.sh:
  - kind in fixed proportions (--kinds; the counts rounded, the effects taking the remainder): `effect`, one
    effect drawn uniformly from those the reading can see, at a strength drawn uniformly from its realistic
    range (`cohesim effects --csv`: never a model error such as buoyancy_deficit, never one that only scatters,
    a table never one that needs the frames, a clip never a velocity reading's nor the threshold's bias: a
    clip is thresholded by the diagnosis itself, and synth writes that bias into velocity.csv alone, the
    experimenter's reading); `null`, none; `outside`, a
    cause that is not a candidate: the bath's temperature off by 2-5 K either way (dodecane's density and
    viscosity at that temperature), or the particles' density off by 0.5-1.5% either way;
  - with --power FILE (a power.json of `cohesim diagnose --power`, or a diagnosis.json) the strength is instead
    the detectable strength that table reports times a factor drawn uniformly from --factor (default 1:1,
    exactly the detectable strength), either sign for a two-sided effect; only effects whose detectable
    strength is finite and, times the factor's top, inside the range the diagnosis fits are drawn;
  - the true k uniform over the grid's span but never within 2% of a step from a grid point (by rejection):
    the interpolation between grid points is part of what is scored;
  - the camera: its scale a factor 0.8-1.25 of the base camera's mm/px (log-uniform), lens blur 0.6-1.6 px,
    sensor noise 2-6 grey levels, backlight gradient 0.05-0.25 and vignette 0.1-0.3 (synth records the scale
    and blur in the clip's calibration, all of them in the truth file), as `scale=F blur=B noise=N
    gradient=G vignette=V`; with --fixed-camera every experiment has the middle of those ranges (scale 1, blur
    1.1 px, noise 4, gradient 0.15, vignette 0.2), the camera a power table was made for;
  - each experiment's packing seed P + i (default P = 1000 S), never one of the diagnosis's own seeds.
The draw depends on S only: the same S gives the same experiments, a new S a fresh draw.
"""
import argparse
import csv
import json
import math
import random
import sys

# Dodecane at the paper's 85 C (Table 1) and at 80 C (the bench's outside experiment's values): density linear
# in T, viscosity Arrhenius-like through the two, ln mu = ln mu_85 + b (1/T - 1/T_85).
RHO_85, MU_85, T_85 = 700.0, 0.591e-3, 358.15
DRHO_DT = (704.0 - 700.0) / (80.0 - 85.0)
B_MU = math.log(0.618e-3 / 0.591e-3) / (1 / 353.15 - 1 / 358.15)
PARTICLE_DENSITY = 853.0


def bath_off(dT):
    rho = RHO_85 + DRHO_DT * dT
    mu = MU_85 * math.exp(B_MU * (1 / (T_85 + dT) - 1 / T_85))
    return f"--set fluid.density={rho:.6g} --set fluid.viscosity={mu:.6g}"


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--n", type=int, required=True)
    a.add_argument("--seed", type=int, required=True)
    a.add_argument("--effects-csv", required=True)
    a.add_argument("--reading", choices=["table", "clip"], required=True)
    a.add_argument("--k-grid", required=True)
    a.add_argument("--kinds", default="effect:0.7,null:0.2,outside:0.1")
    a.add_argument("--first-packing", type=int, default=0)
    a.add_argument("--power", default="")
    a.add_argument("--factor", default="1:1")
    a.add_argument("--fixed-camera", action="store_true")
    o = a.parse_args()
    if o.n < 1 or o.seed < 1:
        sys.exit("withheld_draw.py: --n and --seed must be >= 1")
    first, last, step = (float(x) for x in o.k_grid.split(":"))
    if not (last > first and step > 0):
        sys.exit(f"withheld_draw.py: bad --k-grid '{o.k_grid}'")
    grid = [first + i * step for i in range(int(round((last - first) / step)) + 1)]
    shares = {}
    for item in o.kinds.split(","):
        kind, share = item.split(":")
        if kind not in ("effect", "null", "outside"):
            sys.exit(f"withheld_draw.py: unknown kind '{kind}' in --kinds")
        shares[kind] = float(share)
    counts = {k: int(round(o.n * shares.get(k, 0))) for k in ("null", "outside")}
    counts["effect"] = o.n - counts["null"] - counts["outside"]
    if counts["effect"] < 0:
        sys.exit(f"withheld_draw.py: --kinds '{o.kinds}' asks for more than {o.n} experiments")

    factor = [float(x) for x in o.factor.split(":")]
    if len(factor) != 2 or not (0 < factor[0] <= factor[1]):
        sys.exit(f"withheld_draw.py: bad --factor '{o.factor}' (LO:HI, 0 < LO <= HI)")
    detectable = {}
    if o.power:
        try:
            with open(o.power) as f:
                table = json.load(f)["power"]
            for row in table:
                d = row["detectable"]  # null: never detectable
                if d is not None and math.isfinite(float(d)) and float(d) > 0:
                    detectable[row["effect"]] = float(d)
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"withheld_draw.py: --power '{o.power}': no power table ({e})")
    effects = []
    with open(o.effects_csv) as f:
        for row in csv.DictReader(f):
            if row["named_only"] == "1" or row["shifts_mean"] == "0":
                continue
            if o.reading == "table" and row["needs_frames"] == "1":
                continue
            if o.reading == "clip" and row["velocity_reading"] == "1":
                continue
            # The threshold's bias is the experimenter's reading of the frames: synth applies it to velocity.csv,
            # not to footage.mp4, which the diagnosis thresholds itself. Drawn for a clip, it is a null.
            if o.reading == "clip" and row["effect"] == "threshold_bias":
                continue
            lo, hi = float(row["realistic_low"]), float(row["realistic_high"])
            if o.power:
                # At the detectable strength: either sign where the effect is two-sided, none beyond the range the
                # diagnosis fits (its maximum strength, or 5 times its default where it has none).
                d = detectable.get(row["effect"])
                top = float(row["max_strength"]) or 5 * float(row["default_strength"])
                if d is None or d * factor[1] > top:
                    continue
                effects.append((row["effect"], d, row["two_sided"] == "1"))
                continue
            if not hi > lo:
                continue
            effects.append((row["effect"], lo, hi))
    if counts["effect"] and not effects:
        sys.exit("withheld_draw.py: no effect this reading can see has a realistic range"
                 + (" and a detectable strength in --power" if o.power else ""))

    rng = random.Random(o.seed)
    kinds = ["effect"] * counts["effect"] + ["null"] * counts["null"] + ["outside"] * counts["outside"]
    rng.shuffle(kinds)
    packing = o.first_packing if o.first_packing > 0 else 1000 * o.seed
    for i, kind in enumerate(kinds):
        while True:
            k = rng.uniform(grid[0], grid[-1])
            if min(abs(k - g) for g in grid) > 0.02 * step:
                break
        k = round(k, 1)
        if kind == "effect":
            if o.power:
                name, d, two_sided = rng.choice(effects)
                s = d * rng.uniform(factor[0], factor[1])
                if two_sided and rng.random() < 0.5:
                    s = -s
            else:
                name, lo, hi = rng.choice(effects)
                s = rng.uniform(lo, hi)
            args = f"--effect {name}={s:.6g}"
            label = f"d{o.seed}-{i + 1:03d}-{name}"
        elif kind == "null":
            args, label = "", f"d{o.seed}-{i + 1:03d}-null"
        else:
            if rng.random() < 0.5:
                dT = rng.choice([-1, 1]) * rng.uniform(2, 5)
                args, label = bath_off(dT), f"d{o.seed}-{i + 1:03d}-bath{dT:+.1f}K"
            else:
                f = rng.choice([-1, 1]) * rng.uniform(0.005, 0.015)
                args = f"--set particles.density={PARTICLE_DENSITY * (1 + f):.6g}"
                label = f"d{o.seed}-{i + 1:03d}-density{100 * f:+.2f}pct"
        if o.fixed_camera:
            camera = "scale=1.0000 blur=1.100 noise=4.000 gradient=0.150 vignette=0.200"
        else:
            camera = (f"scale={math.exp(rng.uniform(math.log(0.8), math.log(1.25))):.4f} blur={rng.uniform(0.6, 1.6):.3f} "
                      f"noise={rng.uniform(2, 6):.3f} gradient={rng.uniform(0.05, 0.25):.3f} vignette={rng.uniform(0.1, 0.3):.3f}")
        print(f"{label}|{kind}|{args}|{k:g}|{camera}|{packing + i}")


if __name__ == "__main__":
    main()

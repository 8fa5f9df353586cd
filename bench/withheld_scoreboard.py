#!/usr/bin/env python3
"""The withheld-effect benchmark's scoreboard: each experiment's truth (DIR.truth.toml, written by
`cohesim synth`, never read by the diagnosis) against its diagnosis (diagnosis.json).

  withheld_scoreboard.py OUT 'name|kind|synth args' ...

kind: effect (the withheld effects are candidates), null (nothing withheld), outside (the cause is not a
candidate). Scored as issue 9 asks:
  effect:  top-1 right (the verdict names a withheld effect), its strength inside the reported interval,
           the gap's shrinkage (1 - chi2 after / chi2 before) of the named effect;
  null:    the verdict is "no significant gap";
  outside: the verdict is "unexplained" (a named effect is a false attribution; "no significant gap" is not
           one, but is not the target either).
"""
import json
import os
import sys
import tomllib


def main():
    out, rows = sys.argv[1], sys.argv[2:]
    lines, score = [], {"effect": [], "null": [], "outside": []}
    print(f"{'experiment':<16} {'kind':<8} {'withheld':<34} {'verdict':<20} {'strength [interval]':<30} {'shrink':>6}  result")
    for row in rows:
        name, kind, _ = row.split("|", 2)
        diag = os.path.join(out, "diagnoses", name, "diagnosis.json")
        truth_file = os.path.join(out, "experiments", name + ".truth.toml")
        if not os.path.isfile(diag) or not os.path.isfile(truth_file):
            continue
        with open(diag) as f:
            d = json.load(f)
        with open(truth_file, "rb") as f:
            truth = tomllib.load(f)
        withheld = {e: truth["effect"][e]["strength"] for e in truth.get("effects", [])}
        verdict = d["verdict"]
        fit = next((w for w in d["which"] if w["effect"] == verdict), None)
        strength = f"{fit['strength']:.4g} [{fit['interval'][0]:.4g}, {fit['interval'][1]:.4g}]" if fit else ""
        shrink = fit["gap_reduction"] if fit else None
        if kind == "effect":
            right = verdict in withheld
            inside = right and fit["interval"][0] <= withheld[verdict] <= fit["interval"][1]
            score["effect"].append((right, inside, shrink if right else None))
            result = ("right" if right else "WRONG") + (", inside" if inside else (", outside the interval" if right else ""))
        elif kind == "null":
            ok = verdict == "no significant gap"
            score["null"].append(ok)
            result = "right" if ok else "FALSE ALARM"
        else:
            named = verdict not in ("unexplained", "no significant gap")
            score["outside"].append((verdict == "unexplained", named))
            result = "right" if verdict == "unexplained" else ("FALSE ATTRIBUTION" if named else "missed (no gap)")
        what = ", ".join(f"{e}={s:g}" for e, s in withheld.items()) or ("-" if kind == "null" else "outside: " + row.split("|", 2)[2].replace("--set ", ""))
        print(f"{name:<16} {kind:<8} {what[:34]:<34} {verdict[:20]:<20} {strength:<30} {'' if shrink is None else f'{shrink:6.2f}':>6}  {result}")

    e, n, o = score["effect"], score["null"], score["outside"]
    print()
    if e:
        right = sum(r for r, _, _ in e)
        inside = sum(i for _, i, _ in e)
        shrinks = [s for _, _, s in e if s is not None]
        mean = sum(shrinks) / len(shrinks) if shrinks else float("nan")
        print(f"in-library: top-1 {right}/{len(e)} = {right / len(e):.0%} (target >= 90%); strength inside the interval {inside}/{right}; "
              f"mean gap shrinkage {mean:.0%} (target >= 70%)")
    if n:
        print(f"null: {sum(n)}/{len(n)} no significant gap (target: all)")
    if o:
        print(f"outside the candidates: {sum(u for u, _ in o)}/{len(o)} unexplained, {sum(f for _, f in o)} false attributions (target: all unexplained, none false)")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The withheld-effect benchmark's scoreboard: each experiment's truth (DIR.truth.toml, written by
`cohesim synth`, never read by the diagnosis) against its diagnosis (diagnosis.json).

  withheld_scoreboard.py [--own-power] OUT DIAGNOSES 'name|kind|synth args' ...

OUT/experiments holds the experiments and their truths, DIAGNOSES/<name>/diagnosis.json the diagnoses.

kind: effect (the withheld effects are candidates), null (nothing withheld), outside (the cause is not a
candidate). Scored so:
  effect:  top-1 right (the verdict names withheld effects only: one of a mixture's two, or both, "a + b"),
           and apart from it the ranking's first (the candidate with the best criterion is a withheld one,
           whether or not the verdict names it: the ranking is right where the verdict withholds its word),
           with --own-power (every effect made at the detectable strength its null twin's diagnosis reports:
           `withheld_effects.sh --draw-own-power`) the share named right, against the 80% that strength means;
           kind `never` is an effect its twin called never detectable, not made, only counted;
           each named strength inside its reported interval,
           the gap's shrinkage of the named effect (its gap_reduction: 1 - chi2 after / chi2 before, both
           read under the same variances);
           and the withheld effect's signal: its signatures (diagnosis.json) at the true strengths, in
           predictive sd at the base's k, summed in quadrature over the observables. Below the 0.01 gap
           test's threshold (the chi-square quantile for as many observables) no diagnosis can see it;
           and whether the diagnosis itself says it could see the effect: the true strength at or above the
           candidate's detectable strength (80% power; blind, it uses no truth);
           a wrong verdict that the diagnosis itself flagged as alike to the withheld effect (it said these
           data cannot tell them apart) is counted apart, and still as wrong;
  every kind: k, the true k inside the 90% interval reported beside the verdict (the named effect's refitted
           k, the pair's, or the base's when none is named);
  null:    the verdict is "no significant gap"; so too for an effect the reading cannot show (the diagnosis
           lists it as skipped: a table's velocity window, when the clip is diagnosed);
  outside: the verdict is "unexplained" (a named effect is a false attribution; "no significant gap" is not
           one, but is not the target either). When the experiment's own cause was a candidate (a candidate of
           the user's own named as the experiment, `withheld_effects.sh --outside-candidates`), its signal is
           given, and naming it is right.
"""
import json
import math
import os
import sys
import tomllib


def chi2_quantile(p_upper, dof):
    """The chi-square value with upper tail p_upper, by bisection on the regularised lower gamma's series."""
    def lower(x):  # P(dof/2, x/2)
        a, z = dof / 2, x / 2
        term = total = 1 / a
        n = 1
        while term > 1e-15 * total:
            term *= z / (a + n)
            total += term
            n += 1
        return total * math.exp(-z + a * math.log(z) - math.lgamma(a))
    lo, hi = 0.0, 10.0 * dof + 100
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if 1 - lower(mid) > p_upper else (lo, mid)
    return 0.5 * (lo + hi)


def binomial_band(n, p, tail=0.05):
    """The counts of a binomial(n, p) inside its central 1 - 2 tail: the smallest lo with P(X < lo) > tail
    turned round, the largest hi with P(X > hi) <= tail (exact sums)."""
    pmf = [math.comb(n, x) * p ** x * (1 - p) ** (n - x) for x in range(n + 1)]
    below, lo = 0.0, 0
    while lo < n and below + pmf[lo] <= tail:
        below += pmf[lo]
        lo += 1
    above, hi = 0.0, n
    while hi > 0 and above + pmf[hi] <= tail:
        above += pmf[hi]
        hi -= 1
    return lo, hi


def signal(d, withheld):
    """The withheld effects' shift of the observables, in predictive sd, in quadrature (None if not candidates)."""
    fits = {w["effect"]: w for w in d["which"]}
    if not withheld or any(e not in fits or "signature" not in fits[e] for e in withheld):
        return None
    sd = [h["sd_before"] for h in d["how_far"]]
    shift = [sum(s * fits[e]["signature"][j] for e, s in withheld.items()) for j in range(len(sd))]
    return math.sqrt(sum((x / s) ** 2 for x, s in zip(shift, sd)))


def detectable_text(d, effect):
    """A candidate's detectable strength as text ("never" when k absorbs it)."""
    t = next(w for w in d["which"] if w["effect"] == effect).get("detectable")
    return "never" if t is None else f"{t:.3g}"


def detectable_ratio(d, withheld):
    """A single withheld effect's true |strength| over the detectable strength its diagnosis reports (None
    for a mixture, an effect not a candidate, or one never detectable)."""
    if len(withheld) != 1:
        return None
    (e, s), = withheld.items()
    t = next((w.get("detectable") for w in d["which"] if w["effect"] == e), None)
    return abs(s) / t if t else None


def detectable(d, withheld):
    """The diagnosis's own word on whether it could see the withheld effects (blind: from its candidates'
    detectable strengths, 80% power, in diagnosis.json): the true |strength| of at least one reaches it.
    None when the diagnosis gives none (an older one) or the effects are not candidates."""
    fits = {w["effect"]: w for w in d["which"]}
    known = [(fits[e]["detectable"], s) for e, s in withheld.items() if e in fits and "detectable" in fits[e]]
    if not known:
        return None
    return any(t is not None and abs(s) >= t for t, s in known)


def k_true(truth):
    """The k the experiment was made with: its resolved case's cohesion energy density."""
    return tomllib.loads(truth["run"]["case"])["cohesion"]["k"]


def k_reported(d, verdict):
    """The k beside the verdict and its 90% interval (None in a diagnosis without intervals)."""
    mix = d.get("mixture")
    fit = mix if mix and verdict == " + ".join(mix["effects"]) else next((w for w in d["which"] if w["effect"] == verdict), d)
    return fit["k"], fit.get("k_interval")


def pinned_at_grid_end(d, k_fit):
    """The named fit's k at an end of the k grid (within a hundredth of its first step): the effect may have
    absorbed what k would have done beyond it. Without the grid (an older diagnosis.json), the diagnosis's own flag."""
    grid = d.get("k_grid")
    if not grid or len(grid) < 2:
        return bool(d.get("k_at_grid_end"))
    tol = 0.01 * (grid[1] - grid[0])
    return k_fit <= grid[0] + tol or k_fit >= grid[-1] - tol


def main():
    args = sys.argv[1:]
    own_power = bool(args) and args[0] == "--own-power"
    if own_power:
        args = args[1:]
    out, diagnoses, rows = args[0], args[1], args[2:]
    never = sum(1 for row in rows if row.split("|", 2)[1] == "never")
    lines, score = [], {"effect": [], "null": [], "outside": [], "unseen": [], "own_cause": []}
    ranked, k_inside = [], []
    per_effect = {}  # withheld effect -> [(named right, detectable by the diagnosis's own word)]
    covered = []     # named right: (strength inside its interval, k inside its interval, k pinned at the grid's end)
    null_named = []  # a null: an effect named (a false attribution), not merely a gap left unexplained
    near = []        # drawn within 0.8-1.25 of its own reported detectable strength: (named right, or one alike)
    print(f"{'experiment':<16} {'kind':<8} {'withheld':<34} {'signal':>6} {'verdict':<20} {'strength [interval]':<30} {'shrink':>6} "
          f"{'k [interval]':<24} {'ranked 1st':<20} result")
    visible = None
    flagged, seeable = [], []
    for row in rows:
        name, kind, _ = row.split("|", 2)
        diag = os.path.join(diagnoses, name, "diagnosis.json")
        truth_file = os.path.join(out, "experiments", name + ".truth.toml")
        if not os.path.isfile(diag) or not os.path.isfile(truth_file):
            continue
        with open(diag) as f:
            d = json.load(f)
        with open(truth_file, "rb") as f:
            truth = tomllib.load(f)
        withheld = {e: truth["effect"][e]["strength"] for e in truth.get("effects", [])}
        verdict = d["verdict"]
        visible = math.sqrt(chi2_quantile(d["alpha"], len(d["how_far"])))
        # An outside experiment whose cause was given as a candidate of its own name, at strength 1 (the change).
        own_cause = kind == "outside" and any(w["effect"] == name for w in d["which"])
        sig = signal(d, withheld) if kind == "effect" else signal(d, {name: 1.0}) if own_cause else None
        # The effects named: one, or two for a mixture ("a + b", diagnosis.json's `mixture`), each with its
        # strength and interval.
        named_fits = {}
        mix = d.get("mixture")
        if mix and verdict == " + ".join(mix["effects"]):
            for q, e in enumerate(mix["effects"]):
                named_fits[e] = (mix["strength"][q], mix["interval"][q])
            shrink = mix["gap_reduction"]
        else:
            fit = next((w for w in d["which"] if w["effect"] == verdict), None)
            if fit:
                named_fits[verdict] = (fit["strength"], fit["interval"])
            shrink = fit["gap_reduction"] if fit else None
        strength = " + ".join(f"{s:.4g} [{i[0]:.4g}, {i[1]:.4g}]" for s, i in named_fits.values())
        k_fit, k_interval = k_reported(d, verdict)
        k_text = f"{k_fit:.0f}" + (f" [{k_interval[0]:.0f}, {k_interval[1]:.0f}]" if k_interval else "")
        if k_interval:
            k_inside.append(k_interval[0] <= k_true(truth) <= k_interval[1])
        first = d["which"][0]["effect"] if d["which"] else "-"
        # A withheld effect this reading cannot show (the velocity window of a table, read off a clip): the
        # experiment is a null one for it.
        unseen = kind == "effect" and all(any(x.startswith(e + ":") for x in d.get("skipped", [])) for e in withheld)
        if unseen:
            ok = verdict == "no significant gap"
            score["unseen"].append(ok)
            result = ("right" if ok else "FALSE ALARM") + " (the effect is not in this reading)"
        elif kind == "effect":
            # Right: every effect named was withheld (one of a mixture's two counts; a second effect named beside
            # a single one withheld does not); inside: each named strength inside its interval.
            right = bool(named_fits) and all(e in withheld for e in named_fits)
            inside = right and all(i[0] <= withheld[e] <= i[1] for e, (_, i) in named_fits.items())
            score["effect"].append((right, inside, shrink if right else None, sig))
            ranked.append((first in withheld, d["gap"]))
            seeable.append(detectable(d, withheld))
            for w in withheld:
                per_effect.setdefault(w, []).append((right, seeable[-1]))
            if right:
                k_in = bool(k_interval) and k_interval[0] <= k_true(truth) <= k_interval[1]
                covered.append((inside, k_in, pinned_at_grid_end(d, k_fit)))
            alike = next((a for a in d.get("alike", []) if {a["a"], a["b"]} & set(named_fits) and {a["a"], a["b"]} & set(withheld) and a["a"] != a["b"]), None)
            flagged.append(not right and alike is not None)
            ratio = detectable_ratio(d, withheld)
            if ratio is not None and 0.8 <= ratio <= 1.25:
                near.append((right, right or alike is not None))
            both = len(withheld) > 1 and right and set(named_fits) == set(withheld)
            result = ("right" if right else "WRONG") + (" (both)" if both else "") + (", inside" if inside else (", outside the interval" if right else ""))
            if not right and alike:
                result += f" (flagged alike: {alike['a']} and {alike['b']}, cos {alike['cosine']:.3f})"
            if seeable[-1] is not None:
                froms = ", ".join(f"{e} from {detectable_text(d, e)}" for e in withheld if e in {w['effect'] for w in d['which']})
                result += f"; {'detectable' if seeable[-1] else 'below detection'} ({froms})"
        elif kind == "null":
            ok = verdict == "no significant gap"
            score["null"].append(ok)
            null_named.append(verdict not in ("no significant gap", "unexplained"))
            result = "right" if ok else "FALSE ALARM"
        elif own_cause:
            named = verdict not in ("unexplained", "no significant gap", name)
            score["own_cause"].append((verdict == name, named))
            result = "right (its own cause)" if verdict == name else ("FALSE ATTRIBUTION" if named else "missed (" + verdict + ")")
            alike = next((a for a in d.get("alike", []) if name in (a["a"], a["b"])), None)
            if alike:
                result += f" (flagged alike to {alike['b'] if alike['a'] == name else alike['a']}, cos {alike['cosine']:.3f})"
        else:
            named = verdict not in ("unexplained", "no significant gap")
            score["outside"].append((verdict == "unexplained", named))
            result = "right" if verdict == "unexplained" else ("FALSE ATTRIBUTION" if named else "missed (no gap)")
        what = ", ".join(f"{e}={s:g}" for e, s in withheld.items()) or ("-" if kind == "null" else "outside: " + row.split("|", 2)[2].replace("--set ", ""))
        print(f"{name:<16} {kind:<8} {what[:34]:<34} {'' if sig is None else f'{sig:6.1f}':>6} {verdict[:20]:<20} {strength:<30} "
              f"{'' if shrink is None else f'{shrink:6.2f}':>6} {k_text:<24} {first[:20]:<20} {result}")

    e, n, o = score["effect"], score["null"], score["outside"]
    print()
    def summary(label, rows):
        if not rows:
            return
        right = sum(r for r, _, _, _ in rows)
        inside = sum(i for _, i, _, _ in rows)
        shrinks = [s for _, _, s, _ in rows if s is not None]
        mean = sum(shrinks) / len(shrinks) if shrinks else float("nan")
        print(f"{label}: top-1 {right}/{len(rows)} = {right / len(rows):.0%} (target >= 90%); strength inside the interval {inside}/{right}; "
              f"mean gap shrinkage {mean:.0%} (target >= 70%)")
    summary("in-library", e)
    if e:
        print(f"wrong verdicts the diagnosis flagged as alike to the withheld effect: {sum(flagged)} of {len(e) - sum(r for r, _, _, _ in e)}")
    if e and visible:
        seen = [row for row in e if row[3] is not None and row[3] >= visible]
        print(f"signal: the withheld effect's shift in predictive sd; the gap test at alpha sees {visible:.1f} sd in all")
        summary(f"in-library with signal >= {visible:.1f} sd ({len(seen)} of {len(e)})", seen)
    if e and any(x is not None for x in seeable):
        seen = [row for row, x in zip(e, seeable) if x]
        summary(f"in-library at or above the diagnosis's own detectable strength ({len(seen)} of {len(e)})", seen)
    if ranked:
        print(f"in-library, the ranking's first candidate a withheld effect: {sum(r for r, _ in ranked)}/{len(ranked)} "
              f"({sum(r for r, g in ranked if g)} of them with a gap found), against {sum(r for r, _, _, _ in e)} named by the verdict")
    if n:
        print(f"null: {sum(n)}/{len(n)} no significant gap; an effect named (false attribution) in {sum(null_named)} "
              f"of {len(n)} = {sum(null_named) / len(n):.1%}")
    if per_effect:
        print("per withheld effect: named right / experiments (at or above its detectable strength: right / of them)")
        for w in sorted(per_effect):
            rows_w = per_effect[w]
            above = [r for r, x in rows_w if x]
            print(f"  {w:<20} {sum(r for r, _ in rows_w)}/{len(rows_w)}   ({sum(above)}/{len(above)})")
    if near:
        lo, hi = binomial_band(len(near), 0.8)
        print(f"drawn at 0.8-1.25 times the detectable strength its own diagnosis reports ({len(near)}): named right in "
              f"{sum(r for r, _ in near)} = {sum(r for r, _ in near) / len(near):.0%} (target 70-90%; the 90% binomial band "
              f"about 80% for {len(near)}: {lo / len(near):.0%}-{hi / len(near):.0%}), it or an effect flagged alike to it "
              f"in {sum(a for _, a in near)}")
    if own_power and e:
        right = sum(r for r, _, _, _ in e)
        lo, hi = binomial_band(len(e), 0.8)
        print(f"made at the detectable strength its null twin's diagnosis reports ({len(e)}; {never} more never detectable "
              f"in their twins, not made): named right in {right} = {right / len(e):.0%} (target 70-90%; the 90% binomial "
              f"band about 80% for {len(e)}: {lo / len(e):.0%}-{hi / len(e):.0%})")
    if covered:
        c = len(covered)
        s_in = sum(i and not pinned for i, _, pinned in covered)
        k_in = sum(k and not pinned for _, k, pinned in covered)
        lo, hi = binomial_band(c, 0.9)
        print(f"coverage over the {c} effects named right (a named fit with k at the grid's end a miss): strength's 90% interval "
              f"{s_in}/{c} = {s_in / c:.0%}, k's {k_in}/{c} = {k_in / c:.0%} (the 90% binomial band for {c}: "
              f"{lo / c:.0%}-{hi / c:.0%})")
    if score["unseen"]:
        u = score["unseen"]
        print(f"withheld effects this reading cannot show: {sum(u)}/{len(u)} no significant gap (scored as null)")
    if o:
        print(f"outside the candidates: {sum(u for u, _ in o)}/{len(o)} unexplained, {sum(f for _, f in o)} false attributions (target: all unexplained, none false)")
    if k_inside:
        print(f"k: the true k inside the interval beside the verdict in {sum(k_inside)} of {len(k_inside)} experiments")
    if score["own_cause"]:
        c = score["own_cause"]
        print(f"outside, their causes given as candidates: {sum(r for r, _ in c)}/{len(c)} named their own cause, {sum(f for _, f in c)} another")


if __name__ == "__main__":
    main()

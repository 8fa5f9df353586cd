#!/usr/bin/env python3
"""The summary of bench/paper_calibration.sh: k from Table 3 with each model and reading, and the diagnoses.

Usage: bench/paper_calibration.py WORK_DIR RESULTS_DIR

Reads WORK_DIR/calibrate-*/calibration.json, young-*/calibration.json and diagnose-*/diagnosis.json (each checked
to be a JSON object with the fields read), copies each diagnosis.json and report.md to RESULTS_DIR/<name>/, and
writes RESULTS_DIR/calibration.md: one row per calibration (k, its 90% interval, whether the interval reaches the
grid's end, the paper's correlation-method k beside it) and one per diagnosis (the verdict, its strength and
interval, k, the gap's reduction, the candidates flagged alike). Parts not yet run are listed as missing.
"""
import glob
import json
import os
import shutil
import sys

from run_files import fail


def load(path, fields):
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if not isinstance(j, dict) or any(k not in j for k in fields):
        fail(f"{path}: not a cohesim result (one of {', '.join(fields)} is missing)")
    return j


def main():
    if len(sys.argv) != 3:
        fail("usage: paper_calibration.py WORK_DIR RESULTS_DIR")
    work, results = sys.argv[1:]
    if not os.path.isdir(work):
        fail(f"{work}: no such directory")
    os.makedirs(results, exist_ok=True)
    lines = ["# k from the paper's experiment (Table 3, 85 °C), and the diagnoses", "",
             f"Made by `bench/paper_calibration.sh` from `{os.path.abspath(work)}`.", "",
             "| calibration | k (J/m³) | 90% interval | at the grid's end | correlation method's k | grid | packings |",
             "|---|---|---|---|---|---|---|"]
    wanted = [f"calibrate-{m}-{r}" for m in ("physical", "as-published") for r in ("front", "centroid")]
    wanted += [f"calibrate-physical-{r}-fine" for r in ("front", "centroid")]
    wanted += [f"young-{y}-{r}" for y in ("5e5", "1e6", "2e6") for r in ("front", "centroid")]
    missing = []
    for name in wanted:
        path = os.path.join(work, name, "calibration.json")
        if not os.path.isfile(path):
            missing.append(name)
            continue
        j = load(path, ("k_best", "k_interval", "interval_at_grid_edge", "correlation", "k_grid", "seeds"))
        grid = j["k_grid"]
        lines.append(f"| {name} | {j['k_best']:.0f} | [{j['k_interval'][0]:.0f}, {j['k_interval'][1]:.0f}] | "
                     f"{'yes' if j['interval_at_grid_edge'] else 'no'} | {j['correlation']['k_best']:.0f} | "
                     f"{grid[0]:.0f}-{grid[-1]:.0f} ({len(grid)}) | {j['seeds']} |")
    lines += ["", "| diagnosis | verdict | base k [90%], p | leading candidate: strength [90%] | its k [90%] | gap reduced | alike |",
              "|---|---|---|---|---|---|---|"]
    for name in ("diagnose-fig13-physical", "diagnose-fig13-physical-fine", "diagnose-table3-physical",
                 "diagnose-table3-as-published"):
        path = os.path.join(work, name, "diagnosis.json")
        if not os.path.isfile(path):
            missing.append(name)
            continue
        j = load(path, ("verdict", "which", "k", "k_interval", "p", "alike"))
        # The leading candidate, named or not (a verdict of no gap still ranks them).
        top = j["which"][0] if j["which"] else None
        base = f"{j['k']:.0f} [{j['k_interval'][0]:.0f}, {j['k_interval'][1]:.0f}], p = {j['p']:.2g}"
        strength = (f"{top['effect']} {top['strength']:.3g} [{top['interval'][0]:.3g}, {top['interval'][1]:.3g}]"
                    f"{'' if top.get('explains') else ' (not named)'}" if top else "—")
        k = f"{top['k']:.0f} [{top['k_interval'][0]:.0f}, {top['k_interval'][1]:.0f}]" if top else "—"
        reduced = f"{100 * top['gap_reduction']:.0f}%" if top else "—"
        alike = "; ".join(f"{a['a']} ~ {a['b']} (cos {a['cosine']:.2f})" for a in j["alike"]) or "none"
        lines.append(f"| {name} | {j['verdict']} | {base} | {strength} | {k} | {reduced} | {alike} |")
        os.makedirs(os.path.join(results, name), exist_ok=True)
        for f in ("diagnosis.json", "report.md"):
            if os.path.isfile(os.path.join(work, name, f)):
                shutil.copy(os.path.join(work, name, f), os.path.join(results, name, f))
    if missing:
        lines += ["", "Not yet run: " + ", ".join(missing) + "."]
    with open(os.path.join(results, "calibration.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(os.path.join(results, "calibration.md"))


if __name__ == "__main__":
    main()

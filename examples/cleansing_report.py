#!/usr/bin/env python3
"""Figures of the electronic-cleansing cohort (examples/cleansing-cohort.sh).

For each scan S of the cohort folder W the script reads W/S/wet/truth.json (the tagged scan's truth), and the detect
folders W/S/off, W/S/on (the tagged scan with cleansing off and on) and W/S/dry (the same scan without its fluid).
A mark detects a polyp when its position lies within the polyp's diameter of the polyp's centre (the study's rule).

Prints: sensitivity for polyps of at least 6 mm by where they lie (under, at, above the fluid), for each run;
false marks per scan (marks on no polyp) for each run and the rise of the tagged scans over their dry twins; and the
candidates that lie on the air-fluid level itself (centre within 3 mm of the level's height, on no polyp and no
mimic, and with no candidate of the dry twin within 5 mm: what the level made, not a fold that happens to lie along
the waterline), for each run.  Writes the same as JSON with --json FILE; --list prints each candidate the level made
(scan, run, position in mm).
"""
import csv
import json
import math
import os
import sys


def load_marks(folder):
    with open(os.path.join(folder, "marks.json")) as f:
        return [m["position"] for m in json.load(f)["marks"]]


def load_candidates(folder):
    with open(os.path.join(folder, "candidates.csv")) as f:
        return [(float(r["x"]), float(r["y"]), float(r["z"])) for r in csv.DictReader(f)]


def near(p, centre, radius):
    return math.dist(p, centre) <= radius


def main(argv):
    if len(argv) < 2:
        print("usage: cleansing_report.py COHORT_FOLDER [--json FILE] [--list]", file=sys.stderr)
        return 2
    root = argv[1]
    out_json = argv[argv.index("--json") + 1] if "--json" in argv else None
    listed = []
    runs = ("off", "on", "dry")
    scans = sorted(d for d in os.listdir(root) if os.path.isfile(os.path.join(root, d, "wet", "truth.json")))
    hits = {r: {"under": [0, 0], "at": [0, 0], "above": [0, 0]} for r in runs}
    false_marks = {r: 0 for r in runs}
    level_candidates = {r: 0 for r in runs}
    used = []
    for s in scans:
        if not all(os.path.isfile(os.path.join(root, s, r, "marks.json")) for r in runs):
            print(f"{s}: incomplete, skipped", file=sys.stderr)
            continue
        used.append(s)
        with open(os.path.join(root, s, "wet", "truth.json")) as f:
            truth = json.load(f)
        polyps = truth["polyps"]
        level = truth.get("fluid_level_y")
        for r in runs:
            marks = load_marks(os.path.join(root, s, r))
            for p in polyps:
                if p["diameter"] < 6.0 or p.get("fluid", "dry") == "dry":
                    continue
                where = p["fluid"]
                hits[r][where][1] += 1
                if any(near(m, p["centre"], p["diameter"]) for m in marks):
                    hits[r][where][0] += 1
            for m in marks:
                if not any(near(m, p["centre"], p["diameter"]) for p in polyps):
                    false_marks[r] += 1
            if level is not None and r != "dry":
                dry_candidates = load_candidates(os.path.join(root, s, "dry"))
                for c in load_candidates(os.path.join(root, s, r)):
                    if abs(c[1] - level) > 3.0:
                        continue
                    if any(near(c, p["centre"], p["diameter"]) for p in polyps):
                        continue
                    if any(near(c, m["centre"], 0.5 * m["diameter"] + 3.0) for m in truth["mimics"]):
                        continue
                    # the anatomy there (a fold lying along the waterline) gives a candidate in the dry twin too
                    if any(near(c, d, 5.0) for d in dry_candidates):
                        continue
                    level_candidates[r] += 1
                    listed.append((s, r, c))
    n = len(used)
    if n == 0:
        print("no complete scan", file=sys.stderr)
        return 1
    report = {"scans": used, "sensitivity_6mm": {}, "false_marks_per_scan": {}, "level_candidates": level_candidates}
    print(f"{n} scans: {', '.join(used)}")
    print("polyps >= 6 mm detected by a mark (tagged scan, cleansing off / on; dry twin):")
    for where in ("under", "at", "above"):
        row = []
        for r in runs:
            k, total = hits[r][where]
            row.append(f"{r} {k}/{total}" + (f" ({100.0 * k / total:.1f} %)" if total else ""))
            report["sensitivity_6mm"].setdefault(where, {})[r] = [k, total]
        print(f"  {where:6s} " + "; ".join(row))
    for r in runs:
        report["false_marks_per_scan"][r] = false_marks[r] / n
    print("false marks per scan: " + "; ".join(f"{r} {false_marks[r] / n:.2f}" for r in runs) +
          f"; rise with cleansing on over the dry twins {(false_marks['on'] - false_marks['dry']) / n:+.2f}")
    print("candidates made by the air-fluid level (not a polyp, a mimic or one of the dry twin's): " +
          "; ".join(f"{r} {level_candidates[r]}" for r in ("off", "on")))
    if "--list" in argv:
        for s, r, c in listed:
            print(f"  level candidate: {s} {r} ({c[0]:.1f}, {c[1]:.1f}, {c[2]:.1f})")
    if out_json:
        with open(out_json, "w") as f:
            json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

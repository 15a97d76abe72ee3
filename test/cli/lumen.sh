#!/usr/bin/env bash
# The colon lumen from the command line on a randomized coronal scan whose rectal catheter has an open air
# channel joining the colon to the outside air: the lumen is found, the cut is reported by candidates
# --verbose and in detect's summary.json (on the catheter's axis, a channel's cross-section), and every
# polyp of at least 6 mm is found.
# usage: lumen.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
cli_start "$2"
json() { python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }

"$cad" phantom --randomize --stratum any --seed 109 --format nrrd --out scan > /dev/null 2>&1; check "phantom" $?
json scan/truth.json "d['conditions']['plane'] == 'coronal' and d['conditions']['rectal_tube_open'] and \
  [m['detail'] for m in d['mimics'] if m['kind'] == 'rectal_tube'] == ['open to the outside air']"
check "a coronal scan with a catheter open to the outside air" $?

"$cad" candidates --image scan/volume.nrrd --out c.csv --verbose 2> err.txt; check "candidates runs" $?
check "no lost lumen" "$(! grep -q 'no colon lumen' err.txt; echo $?)"
check "the cut is reported" "$([ "$(grep -c '^cut: component' err.txt)" -eq 1 ]; echo $?)"
python3 - scan/truth.json c.csv <<'PY'
import csv, json, math, sys
truth = json.load(open(sys.argv[1]))
centres = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in csv.DictReader(open(sys.argv[2]))]
big = [p for p in truth["polyps"] if p["diameter"] >= 6.0]
found = [p for p in big if any(math.dist(c, p["centre"]) <= p["diameter"] for c in centres)]
print(f"  {len(found)}/{len(big)} polyps >= 6 mm found among {len(centres)} candidates")
sys.exit(0 if big and len(found) == len(big) else 1)
PY
check "every polyp >= 6 mm found" $?

"$cad" detect --image scan/volume.nrrd --out det --quiet --render none > /dev/null; check "detect runs" $?
python3 - scan/truth.json det/summary.json <<'PY'
import json, math, sys
truth, summary = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
tube = [m for m in truth["mimics"] if m["kind"] == "rectal_tube"][0]
cuts = summary["lumen"]["channel_cuts"]
def to_path(p):  # distance from p to the catheter's axis (a polyline)
    best = 1e300
    for a, b in zip(tube["path"], tube["path"][1:]):
        ab = [y - x for x, y in zip(a, b)]
        t = max(0.0, min(1.0, sum(u * (q - x) for u, q, x in zip(ab, p, a)) / sum(u * u for u in ab)))
        best = min(best, math.dist(p, [x + t * u for x, u in zip(a, ab)]))
    return best
ok = len(cuts) == 1 and len(cuts[0]["centre_mm"]) == 3
ok = ok and 0 < cuts[0]["area_mm2"] < math.pi * (tube["diameter"] / 2) ** 2
ok = ok and to_path(cuts[0]["centre_mm"]) <= tube["diameter"] / 2
ok = ok and summary["counts"]["lumen_voxels"] > 0 and summary["counts"]["candidates"] > 0
print(f"  cut {cuts}, {to_path(cuts[0]['centre_mm']):.1f} mm from the catheter's axis" if cuts else "  no cut")
sys.exit(0 if ok else 1)
PY
check "summary.json: the channel cut on the catheter's axis" $?

cli_finish "lumen cli"

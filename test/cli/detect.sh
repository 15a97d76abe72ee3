#!/usr/bin/env bash
# polyp-cad detect and study from the command line: outputs, identical results for 1 and 2 threads, and
# bad input (a clear one-line message, a non-zero exit, no half-written output folder).
# usage: detect.sh POLYP_CAD MAKE_TEST_VOLUME WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 make=$2 work=$3
cli_start "$3"
json() { python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }

"$cad" phantom --out scanA --seed 3 --size 200,200,120 --polyps 3 --format dicom > /dev/null; check "phantom A" $?
"$cad" phantom --out scanB --seed 4 --size 200,200,120 --polyps 3 --format nrrd > /dev/null; check "phantom B" $?

"$cad" detect --dicom scanA/dicom --out detA1 --threads 1 --quiet > run.json; check "detect runs" $?
for f in candidates.csv marks.json streamlines.vtp summary.json; do
  [ -s "detA1/$f" ]; check "detect writes $f" $?
done
json detA1/marks.json "d['series_instance_uid'] != '' and d['study_instance_uid'] != '' and isinstance(d['marks'], list)"
check "marks.json: identifiers from the DICOM series and a list of marks" $?
json detA1/marks.json "all(len(m['position']) == 3 and m['diameter_mm'] > 0 and 0 <= m['score'] <= 1 for m in d['marks'])"
check "marks: position, diameter, score" $?
json detA1/summary.json "d['counts']['candidates'] > 0 and d['seconds']['total'] > 0 and d['parameters']['sigma_mm'] == 2"
check "summary.json: counts, seconds, parameters" $?
json detA1/summary.json "d['lumen']['channel_cuts'] == []"
check "summary.json: no channel cut in the fixed phantom" $?
head -1 detA1/candidates.csv | grep -q '^id,x,y,z,voxels,winding_angle,'; check "candidates.csv header" $?
grep -q 'Name="candidate"' detA1/streamlines.vtp && grep -q 'Name="selected"' detA1/streamlines.vtp
check "streamlines.vtp carries candidate and selection arrays" $?

"$cad" detect --dicom scanA/dicom --out detA2 --threads 2 --quiet > /dev/null
cmp -s detA1/candidates.csv detA2/candidates.csv && cmp -s detA1/marks.json detA2/marks.json
check "identical candidates.csv and marks.json for 1 and 2 threads" $?

# Bad input.
expect_error "unreadable series" 1 "no such file" "$cad" detect --dicom nothere --out bad1 --quiet
check "no output folder after a failed read" "$([ ! -e bad1 ] && ! ls -a | grep -q '\.bad1\.tmp'; echo $?)"
"$make" flat flat.nrrd && "$make" torus torus.nrrd
expect_error "no air" 1 "no air in the volume" "$cad" detect --image flat.nrrd --out bad2 --quiet
expect_error "no colon: one line naming the cause" 1 "no colon lumen: .* was dropped as " "$cad" detect \
  --image torus.nrrd --out bad2 --quiet
"$cad" detect --image torus.nrrd --out bad2 --quiet --verbose 2> err.txt
check "no colon, --verbose: the lumen's decisions, then the one-line error" \
  "$(grep -q '^air component 1: ' err.txt && grep -q '^lumen: 0 voxels' err.txt && \
     [ "$(grep -c 'error' err.txt)" -eq 1 ] && tail -1 err.txt | grep -q 'error: no colon lumen: '; echo $?)"
check "no output folder when no colon is found" "$([ ! -e bad2 ]; echo $?)"
cp -r detA1 keep && echo marker > keep/marker
expect_error "failed rerun keeps the old folder" 1 "no colon lumen" "$cad" detect --image torus.nrrd --out keep --quiet --force
check "old result intact" "$([ -f keep/marker ] && [ -f keep/marks.json ]; echo $?)"
expect_error "missing parent folder" 1 "parent folder" "$cad" detect --image scanB/volume.nrrd --out no/such/dir --quiet
echo '{"type": "logistic", "features": ["nope"], "mean": [0], "scale": [1], "weights": [1], "bias": 0}' > model.json
expect_error "model with an unknown feature" 1 "unknown feature" "$cad" detect --image scanB/volume.nrrd --out bad3 --model model.json --quiet
expect_error "bad scoring" 2 "logistic|paper" "$cad" detect --image scanB/volume.nrrd --out bad4 --scoring votes
expect_error "bad termination" 2 "paper|closure" "$cad" detect --image scanB/volume.nrrd --out bad4 --termination never
expect_error "negative closure distance" 2 "closure-distance" "$cad" detect --image scanB/volume.nrrd --out bad4 \
  --closure-distance -1
expect_error "zero closure distance" 2 "closure-distance: expected a finite number > 0" "$cad" detect --image scanB/volume.nrrd \
  --out bad4 --closure-distance 0
expect_error "unknown operating point" 2 "expected fp=N" "$cad" detect --image scanB/volume.nrrd --out bad4 \
  --operating-point fp3
expect_error "operating point with an unknown key" 2 "expected fp=N" "$cad" detect --image scanB/volume.nrrd \
  --out bad4 --operating-point sensitivity=0.9
expect_error "fp with the paper's scoring" 2 "threshold=T" "$cad" detect --image scanB/volume.nrrd --out bad4 \
  --scoring paper --operating-point fp=3
expect_error "threshold and operating point" 2 "not both" "$cad" detect --image scanB/volume.nrrd --out bad4 \
  --threshold 0.5 --operating-point fp=3
expect_error "zero max steps" 2 "max-steps" "$cad" detect --image scanB/volume.nrrd --out bad4 --max-steps 0
expect_error "negative hyperbolic tolerance" 2 "hyperbolic-tolerance" "$cad" detect --image scanB/volume.nrrd \
  --out bad4 --hyperbolic-tolerance -0.01
check "no folder after the usage errors" "$([ ! -e bad4 ]; echo $?)"

# Study on a cohort of the two scans (A read from its detect folder, B run).
mkdir -p cohort && mv scanA scanB cohort/ && cp -r detA1 cohort/scanA/detect
"$cad" study --cohort cohort --out study --quiet > table.txt; check "study runs" $?
json study/study.json "d['scans'] == 2 and d['candidates'] > 0 and 'froc_6mm' in d and d['paper']['candidates'] == 331"
check "study.json" $?
[ -s study/detect/scanB/marks.json ] && [ ! -e study/detect/scanA ]; check "detect run for B only" $?
grep -q "winding angle, true positives" table.txt; check "table printed" $?
json study/study.json "[t['termination'] for t in d['termination_rules']] == ['paper']"
check "a cohort partly read from detect folders is reported under its own rule only" $?
# Run on every scan, the study measures both termination rules; no selected line is summed as a loop across a gap
# wider than the closure distance (1 mm).
"$cad" study --cohort cohort --out study2 --rerun --quiet --render none > table2.txt; check "study --rerun runs" $?
json study2/study.json "[t['termination'] for t in d['termination_rules']] == ['paper', 'closure'] and all(
  t['largest_gap_summed_as_loop_mm'] < 1.0 and t['winding_true']['n'] + t['winding_false']['n'] == d['candidates']
  for t in d['termination_rules'])"
check "study.json: both termination rules, no loop summed across a gap" $?
grep -q "^closure  termination: winding TP" table2.txt && head -1 study2/candidates.csv | grep -q ",closure_winding_angle,"
check "table and labelled candidates carry the closure rule beside the paper's" $?
# The labelled candidates: every scan's centres as its detect run wrote them (read or run), and the truth's
# polyp ids, shapes and diameters on the true ones.
python3 - << 'PY'
import csv, json, math, sys
rows = list(csv.DictReader(open("study/candidates.csv")))
for scan, detect in (("scanA", "cohort/scanA/detect"), ("scanB", "study/detect/scanB")):
    mine = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in rows if r["scan"] == scan]
    theirs = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in csv.DictReader(open(detect + "/candidates.csv"))]
    if not mine or sorted(mine) != sorted(theirs):
        sys.exit("%s: centres differ from %s/candidates.csv" % (scan, detect))
    polyps = {p["id"]: p for p in json.load(open("cohort/%s/truth.json" % scan))["polyps"]}
    for r in rows:
        if r["scan"] == scan and r["label"] == "1":
            p = polyps[int(r["polyp"])]
            centre = (float(r["x"]), float(r["y"]), float(r["z"]))
            if r["polyp_shape"] != p["shape"] or math.dist(centre, p["centre"]) > p["diameter"]:
                sys.exit("%s: candidate at %s does not match polyp %s" % (scan, centre, r["polyp"]))
        elif r["scan"] == scan and (r["polyp"] != "-1" or r["polyp_shape"] != ""):
            sys.exit("%s: a false positive names a polyp" % scan)
PY
check "labelled candidates.csv: centres of read and run scans, polyp ids and shapes of the truth" $?
cp -r cohort/scanB cohort2 2> /dev/null; mkdir -p badcohort/scanB && cp cohort/scanB/volume.nrrd badcohort/scanB/
echo '{"polyps": [' > badcohort/scanB/truth.json
expect_error "truth that does not parse" 1 "invalid JSON" "$cad" study --cohort badcohort --out bad5 --quiet
check "no study folder" "$([ ! -e bad5 ]; echo $?)"
python3 -c "
import json; d=json.load(open('cohort/scanB/truth.json')); d['size']=[100,100,50]
json.dump(d, open('badcohort/scanB/truth.json','w'))"
expect_error "truth that does not match the scan" 1 "does not match the scan" "$cad" study --cohort badcohort --out bad6 --quiet
mkdir -p empty
expect_error "empty cohort" 1 "no scan folders" "$cad" study --cohort empty --out bad7 --quiet
expect_error "missing cohort" 1 "no such cohort folder" "$cad" study --cohort nothere --out bad8 --quiet

cli_finish "detect cli"

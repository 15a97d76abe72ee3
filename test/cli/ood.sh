#!/usr/bin/env bash
# Out-of-distribution evaluation from the command line: randomized phantoms of two strata, a training cohort and
# a disjoint test cohort (DICOM); study --train-cohort --leave-one-stratum-out scores each test stratum by a model
# trained without it and reports the FROC per stratum beside the paper's rule; --train-model writes a model whose
# provenance names its training seeds and strata, the evaluated scans and the generator's version, with calibrated
# operating points that detect --operating-point uses; bad requests get one line.
# usage: ood.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
cli_start "$2"
py=$(command -v /usr/bin/python3 || command -v python3)
json() { $py -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }
phantom() { "$cad" phantom --randomize --max-voxels 4 "$@" > /dev/null 2>&1; }

for s in standard low-dose; do
  for k in 1 2; do
    phantom --stratum $s --seed $((500 + k)) --format nrrd --out train/$s-$k; check "training phantom $s $k" $?
  done
  phantom --stratum $s --seed 600 --format dicom --out test/$s; check "test phantom $s" $?
done

features=winding_angle,mean_radius_mm,interior_contrast_hu,protrusion_mm
"$cad" study --cohort test --train-cohort train --leave-one-stratum-out --features $features --render none \
  --train-model model.json --out study --quiet > table.txt
check "study --train-cohort --leave-one-stratum-out runs" $?
json study/study.json "sorted(t['stratum'] for t in d['strata']) == ['all', 'low-dose', 'standard'] and
  all(len(t['froc_6mm_at_1_2_3_4']) == 4 and t['scans'] == (2 if t['stratum'] == 'all' else 1)
      for t in d['strata']) and
  sorted(t['stratum'] for t in d['paper_rule_strata']) == ['all', 'low-dose', 'standard'] and
  d['features'] == '$features'.split(',') and len(d['training_scans']) == 4"
check "study.json: FROC per held-out stratum, the paper rule beside it, the features and the training scans" $?
grep -q "worst stratum" table.txt; check "table.txt names the worst stratum" $?

json model.json "d['features'] == '$features'.split(',') and
  sorted((s['stratum'], s['seed']) for s in d['provenance']['training_scans']) ==
    [('low-dose', 501), ('low-dose', 502), ('standard', 501), ('standard', 502)] and
  all(s.get('generator_version') for s in d['provenance']['training_scans']) and
  sorted(s['name'] for s in d['provenance']['evaluation']['scans']) == ['low-dose', 'standard'] and
  d['default_false_positives_per_scan'] == 3 and len(d['operating_points']) >= 2 and
  all(a['false_positives_per_scan'] < b['false_positives_per_scan'] and a['threshold'] >= b['threshold']
      for a, b in zip(d['operating_points'], d['operating_points'][1:]))"
check "model.json: features, training seeds and strata, generator version, evaluated scans, operating points" $?

# detect with the trained model: a larger false-mark budget marks at least what a smaller one marks.
for op in fp=1 fp=4 threshold=0; do
  "$cad" detect --dicom test/standard/dicom --model model.json --operating-point $op --render none --quiet \
    --out det-${op/=/} > /dev/null
  check "detect --operating-point $op" $?
done
$py - << 'PY'
import csv, json, sys
model = json.load(open("model.json"))
def threshold(fp):  # the most sensitive calibrated point within the budget
    return [p["threshold"] for p in model["operating_points"] if p["false_positives_per_scan"] <= fp][-1]
marks = {op: json.load(open("det-%s/marks.json" % op))["marks"] for op in ("fp1", "fp4", "threshold0")}
rows = list(csv.DictReader(open("det-threshold0/candidates.csv")))
ids = {op: {m["id"] for m in marks[op]} for op in marks}
ok = ids["fp1"] <= ids["fp4"] <= ids["threshold0"] and len(ids["threshold0"]) == len(rows) > 0
# Each mark's score reaches the operating point's threshold, and no unmarked candidate's does.
for op, fp in (("fp1", 1.0), ("fp4", 4.0)):
    t = threshold(fp)
    ok = ok and all(m["score"] >= t for m in marks[op])
    ok = ok and sum(float(r["score"]) >= t for r in rows) == len(marks[op])
print("  marks at fp=1/fp=4/threshold=0:", len(ids["fp1"]), len(ids["fp4"]), len(ids["threshold0"]))
sys.exit(0 if ok else 1)
PY
check "operating points: thresholds from the model, nested marks" $?

# A boosted-trees model: trained the same way, recorded as such, used by detect at its calibrated points; the
# study rescoring the test scans with it gives each candidate the score detect gave it.
"$cad" study --cohort test --train-cohort train --features $features,interior_air_fraction --model-kind trees \
  --boost-rounds 20 --tree-depth 2 --render none --train-model trees.json --out study-trees --quiet > /dev/null
check "study --model-kind trees --train-model" $?
json trees.json "d['type'] == 'boosted-trees' and 1 <= len(d['trees']) <= 20 and
  all(w == 0 for w in d['weights']) and d['provenance']['model_kind'] == 'trees' and
  d['provenance']['boost_rounds'] == 20 and d['provenance']['tree_depth'] == 2 and len(d['operating_points']) >= 1 and
  all(a['false_positives_per_scan'] < b['false_positives_per_scan'] and a['threshold'] >= b['threshold']
      for a, b in zip(d['operating_points'], d['operating_points'][1:]))"
check "trees.json: type, trees, provenance, operating points" $?
"$cad" detect --dicom test/standard/dicom --model trees.json --operating-point fp=4 --render none --quiet \
  --out det-trees > /dev/null
check "detect with a boosted-trees model" $?
"$cad" study --cohort test --model trees.json --render none --out study-rescored --quiet > /dev/null
check "study --model trees.json" $?
$py - << 'PY'
import csv, sys
key = lambda r: (r["x"], r["y"], r["z"])
detected = {key(r): float(r["score"]) for r in csv.DictReader(open("det-trees/candidates.csv"))}
rescored = [r for r in csv.DictReader(open("study-rescored/candidates.csv")) if r["scan"] == "standard"]
ok = len(rescored) == len(detected) > 0 and all(abs(float(r["score"]) - detected[key(r)]) < 1e-6 for r in rescored)
print("  candidates scored by detect and by the study:", len(detected), len(rescored))
sys.exit(0 if ok else 1)
PY
check "the trees model scores a candidate the same in detect and in the study" $?
expect_error "unknown model kind" 2 "--model-kind: unknown model kind 'forest'" "$cad" study --cohort test \
  --train-cohort train --model-kind forest --out bad5 --quiet

expect_error "unknown feature" 2 "unknown feature 'nosuch'" "$cad" study --cohort test --train-cohort train \
  --features winding_angle,nosuch --out bad1 --quiet
expect_error "leave-one-stratum-out alone" 2 "needs --train-cohort or --cross-validate" "$cad" study --cohort test \
  --leave-one-stratum-out --out bad2 --quiet
expect_error "training cohort the test cohort" 2 "must be different folders" "$cad" study --cohort test \
  --train-cohort test --out bad3 --quiet
expect_error "unknown operating point" 2 "--operating-point: expected fp=N" "$cad" detect --dicom test/standard/dicom \
  --operating-point sensitivity=0.9 --out bad4 --quiet
check "no folder for a refused request" "$([ ! -e bad1 ] && [ ! -e bad2 ] && [ ! -e bad3 ] && [ ! -e bad4 ] && [ ! -e bad5 ]; echo $?)"

cli_finish "ood cli"

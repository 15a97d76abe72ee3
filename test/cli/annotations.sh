#!/usr/bin/env bash
# polyp-cad study --train-model on annotated cases: scans whose truth is annotations.csv or annotations.json (the
# polyps a reader found: centre in LPS or declared RAS mm, diameter) in place of the phantom's truth.json give the
# same labelled candidates and the same model; bad annotation files give one line, a non-zero exit and no study
# folder.
# usage: annotations.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
cli_start "$2"
study() { "$cad" study --quiet --render none "$@"; }
no_folder() { [ ! -e "$1" ] && ! ls -a | grep -q "^\.$1\.tmp"; }

for n in 1 2 3; do
  "$cad" phantom --out truth/scan$n --seed $n --size 160,160,100 --polyps 3 --format dicom > /dev/null
  check "phantom $n" $?
done
cp -r truth annotated
# The truth as a site would write it: scan1 in LPS, scan2 in RAS (declared), scan3 as JSON; truth.json removed.
python3 - << 'PY'
import json
for n in (1, 2, 3):
    polyps = json.load(open("annotated/scan%d/truth.json" % n))["polyps"]
    if n == 3:
        doc = {"frame": "LPS", "polyps": [{"id": p["id"], "centre": p["centre"], "diameter_mm": p["diameter"],
                                          "shape": p["shape"]} for p in polyps]}
        json.dump(doc, open("annotated/scan3/annotations.json", "w"))
        continue
    ras = n == 2
    with open("annotated/scan%d/annotations.csv" % n, "w") as out:
        out.write("# frame: %s\n# reader: test\nid,x,y,z,diameter_mm,shape\n" % ("RAS" if ras else "LPS"))
        for p in polyps:
            x, y, z = p["centre"]
            if ras:
                x, y = -x, -y
            out.write("%d,%r,%r,%r,%r,%s\n" % (p["id"], x, y, z, p["diameter"], p["shape"]))
PY
check "annotation files written" $?
rm annotated/scan*/truth.json

study --cohort truth --out study-truth --rerun --cross-validate --train-model model-truth.json > /dev/null
check "study on truth.json runs" $?
study --cohort annotated --out study --rerun --cross-validate --train-model model.json > table.txt 2> err.txt
check "study on annotations runs" $?
[ -s study/study.json ] && [ -s study/candidates.csv ] && [ -s model.json ] && grep -q "winding angle" table.txt
check "study folder, table and model written" $?
! grep -q "note:" err.txt; check "no notes: every annotated centre lies by the lumen" $?
python3 - << 'PY'
import csv, json, sys
def labels(path):
    return [(r["scan"], r["x"], r["y"], r["z"], r["polyp"], r["polyp_shape"], r["polyp_diameter_mm"], r["label"])
            for r in csv.DictReader(open(path))]
mine, theirs = labels("study/candidates.csv"), labels("study-truth/candidates.csv")
if not mine or mine != theirs:
    sys.exit("labelled candidates differ from those of truth.json")
if sum(1 for r in mine if r[-1] == "1") == 0 or sum(1 for r in mine if r[-1] == "0") == 0:
    sys.exit("both classes expected")
if {r[0] for r in mine if r[-1] == "1"} != {"scan1", "scan2", "scan3"}:
    sys.exit("true candidates expected on every scan, the RAS one included")
PY
check "labelled candidates equal those of truth.json (scan2's RAS converted)" $?
cmp -s study/candidates.csv study-truth/candidates.csv; check "labelled candidates.csv identical" $?
python3 - << 'PY'
import json, sys
m, t = json.load(open("model.json")), json.load(open("model-truth.json"))
if m["weights"] != t["weights"] or m["bias"] != t["bias"]:
    sys.exit("the model differs from the one trained on truth.json")
scans = m["provenance"]["training_scans"]
if [s["name"] for s in scans] != ["scan1", "scan2", "scan3"] or \
        [s.get("annotations") for s in scans] != ["annotations.csv", "annotations.csv", "annotations.json"]:
    sys.exit("provenance: %s" % scans)
if "cross_validated_by_scan" not in m["provenance"]:
    sys.exit("provenance without the cross-validated figures")
PY
check "model: the same weights, provenance names the annotation files" $?
# Read from the scans' detect folders instead of run: the same labels.
for n in 1 2 3; do cp -r study/detect/scan$n annotated/scan$n/detect; done
study --cohort annotated --out study-read > /dev/null; check "study reading detect folders runs" $?
python3 - << 'PY'
import csv, sys
def labels(path):
    return [(r["scan"], r["x"], r["y"], r["z"], r["polyp"], r["label"]) for r in csv.DictReader(open(path))]
if labels("study-read/candidates.csv") != labels("study/candidates.csv"):
    sys.exit("labels differ")
PY
check "the same labels from the detect folders" $?
"$cad" detect --dicom annotated/scan1/dicom --out det --model model.json --quiet --render none > /dev/null
check "detect --model the site's model" $?

# Bad annotation files: one line naming the file and the row, exit 1, no study folder.
bad() { # name, annotations file name, contents
  rm -rf "bad-$1" && mkdir -p "bad-$1/scan1" && cp -r truth/scan1/dicom "bad-$1/scan1/" &&
    printf '%b' "$3" > "bad-$1/scan1/$2"
}
bad outside annotations.csv '# frame: LPS\nid,x,y,z,diameter_mm\n1,10,15,-4,8\n2,10,15,500,8\n'
expect_error "centre outside the volume" 1 "annotations.csv: line 4 (polyp 2): centre (10, 15, 500) mm lies outside the scan (LPS x" \
  study --cohort bad-outside --out s1
check "no study folder (outside)" "$(no_folder s1; echo $?)"
# Annotations are checked against the scan even when the study reads an earlier detect run instead of running it.
cp -r study/detect/scan1 bad-outside/scan1/detect
expect_error "centre outside the volume, detect folder read" 1 "annotations.csv: line 4 (polyp 2): centre (10, 15, 500)" \
  study --cohort bad-outside --out s1
check "no study folder (outside, detect read)" "$(no_folder s1; echo $?)"
bad nosize annotations.csv '# frame: LPS\nid,x,y,z,diameter_mm\n1,10,15,-4,\n'
expect_error "missing size" 1 "annotations.csv: line 3 (polyp 1): diameter_mm is missing" \
  study --cohort bad-nosize --out s2
check "no study folder (size)" "$(no_folder s2; echo $?)"
bad json annotations.json '{"frame": "LPS", "polyps": [{"id": 1, "centre": [10, 15, -4], "diameter_mm": 180}]}'
expect_error "absurd size (JSON)" 1 "annotations.json: polyps\[0\] (polyp 1): diameter_mm 180 is above 100 mm" \
  study --cohort bad-json --out s3
bad frame annotations.csv '# frame: RAI\nid,x,y,z,diameter_mm\n'
expect_error "unknown frame" 1 "annotations.csv:1: unknown frame 'RAI'" study --cohort bad-frame --out s4
bad noframe annotations.csv 'id,x,y,z,diameter_mm\n1,10,15,-4,8\n'
expect_error "undeclared frame" 1 "no frame declared" study --cohort bad-noframe --out s5
bad twice annotations.csv '# frame: LPS\nid,x,y,z,diameter_mm\n1,10,15,-4,8\n1,-3,-21,8,6\n'
expect_error "duplicate id" 1 "line 4 (polyp 1): id 1 is given twice (first at line 3)" study --cohort bad-twice --out s6
mkdir -p bad-none/scan1 && cp -r truth/scan1/dicom bad-none/scan1/
expect_error "a scan without a truth file" 1 "has dicom but no truth.json, annotations.csv or annotations.json" \
  study --cohort bad-none --out s7
cp truth/scan1/truth.json bad-twice/scan1/
expect_error "two truth files" 1 "holds both truth.json and annotations.csv" study --cohort bad-twice --out s8
check "no study folders (the others)" "$(for s in s3 s4 s5 s6 s7 s8; do no_folder $s || exit 1; done; echo 0)"

# RAS coordinates in a file declared LPS.  A scan centred on the origin (as the phantoms are) cannot tell them apart
# from LPS ones, which is why the frame must be declared; a field of view off the origin, as a patient's usually is
# in y, can: the phantom's volume moved 150 mm posterior, its polyps with it, their x and y negated.
"$cad" phantom --out shifted --seed 1 --size 160,160,100 --polyps 3 --format nrrd > /dev/null
mkdir -p bad-ras && mv shifted bad-ras/scan1 && rm bad-ras/scan1/.polyp-cad-manifest.json
python3 - << 'PY'
import json, re
path = "bad-ras/scan1/volume.nrrd"
data = open(path, "rb").read()
end = data.index(b"\n\n")
header = data[:end].decode()
origin = [float(v) for v in re.search(r"space origin: \(([^)]*)\)", header).group(1).split(",")]
origin[1] += 150.0
header = re.sub(r"space origin: \([^)]*\)", "space origin: (%r,%r,%r)" % tuple(origin), header)
open(path, "wb").write(header.encode() + data[end:])
truth = json.load(open("bad-ras/scan1/truth.json"))
with open("bad-ras/scan1/annotations.csv", "w") as out:
    out.write("# frame: LPS\nid,x,y,z,diameter_mm\n")
    for p in truth["polyps"]:
        x, y, z = p["centre"]
        out.write("%d,%r,%r,%r,%r\n" % (p["id"], -x, -(y + 150.0), z, p["diameter"]))
PY
rm bad-ras/scan1/truth.json
expect_error "RAS coordinates in an LPS file" 1 \
  "annotations.csv: line 3 (polyp 1): centre (.*) mm lies outside the scan; negated x and y (RAS) it would lie inside: annotations must be LPS" \
  study --cohort bad-ras --out s9
check "no study folder (RAS)" "$(no_folder s9; echo $?)"
grep -q "negated x and y" err1.txt && sed -i 's/^# frame: LPS/# frame: RAS/' bad-ras/scan1/annotations.csv
study --cohort bad-ras --out s10 > /dev/null 2> err.txt
check "the same file declared RAS passes the checks" $?

cli_finish "annotations cli"

#!/usr/bin/env bash
# polyp-cad candidates from the command line: a phantom as NRRD and as a DICOM series, every polyp of at
# least 6 mm found (a candidate centre within the polyp's diameter of its centre), the CSV's header, and
# bad inputs (a clear one-line message, a non-zero exit, no half-written output).
# usage: candidates.sh POLYP_CAD MAKE_TEST_VOLUME WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 make=$2 work=$3
cli_start "$3"
# Every polyp >= 6 mm of truth.json matched by a row of the CSV; prints the counts.
all_found() { # truth.json candidates.csv
  python3 - "$1" "$2" <<'EOF'
import csv, json, math, sys
truth = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
centres = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in rows]
big = [p for p in truth["polyps"] if p["diameter"] >= 6.0]
found = [p for p in big if any(math.dist(c, p["centre"]) <= p["diameter"] for c in centres)]
print(f"  {len(found)}/{len(big)} polyps >= 6 mm found among {len(rows)} candidates")
sys.exit(0 if len(found) == len(big) and big else 1)
EOF
}

"$cad" phantom --out ph --seed 3 --format nrrd 2> /dev/null; check "phantom (nrrd)" $?
"$cad" phantom --out phd --seed 3 --format dicom 2> /dev/null; check "phantom (dicom)" $?

"$cad" candidates --image ph/volume.nrrd --out c.csv 2> err.txt; check "runs on NRRD" $?
check "header" "$(head -1 c.csv | grep -qx 'id,x,y,z,voxels,volume_mm3,extent_mm,mean_si,mean_cv'; echo $?)"
all_found ph/truth.json c.csv; check "every polyp >= 6 mm found (NRRD)" $?
awk -F, 'NR > 1 && !($8 >= 0.8 && $8 <= 1 && $5 > 0 && $1 == NR - 1) { bad = 1 } END { exit bad }' c.csv
check "rows: ids 1.., shape index in [0.8, 1], voxels > 0" $?
check "one summary line" "$([ "$(wc -l < err.txt)" -eq 1 ] && grep -q 'candidates ->' err.txt; echo $?)"

"$cad" candidates --dicom phd/dicom --out d.csv 2> /dev/null; check "runs on DICOM" $?
all_found phd/truth.json d.csv; check "every polyp >= 6 mm found (DICOM)" $?
check "DICOM and NRRD give the same number of candidates" "$([ "$(wc -l < c.csv)" -eq "$(wc -l < d.csv)" ]; echo $?)"

# Stricter settings give fewer candidates.
"$cad" candidates --image ph/volume.nrrd --out strict.csv --seed-si 0.97 --min-cv 0.1 2> /dev/null
check "strict settings: fewer candidates" "$([ "$(wc -l < strict.csv)" -lt "$(wc -l < c.csv)" ]; echo $?)"

# A volume without air is refused with its cause; one whose air is all outside air has no lumen: a warning and a
# header-only file.
"$make" flat flat.nrrd
expect_error "no air" 1 "no air in the volume" "$cad" candidates --image flat.nrrd --out none.csv
"$make" torus torus.nrrd
"$cad" candidates --image torus.nrrd --out none.csv 2> err.txt; check "no lumen: exit 0" $?
check "no lumen: a one-line warning naming the cause" \
  "$([ "$(grep -c 'no colon lumen: .* was dropped as .*; no candidates$' err.txt)" -eq 1 ]; echo $?)"
check "no lumen: header only" "$([ "$(wc -l < none.csv)" -eq 1 ]; echo $?)"

expect_error "no --out" 2 "missing required option --out" "$cad" candidates --image ph/volume.nrrd
expect_error "no input" 2 "exactly one of" "$cad" candidates --out x.csv
expect_error "both inputs" 2 "exactly one of" "$cad" candidates --image ph/volume.nrrd --dicom phd/dicom --out x.csv
expect_error "missing file" 1 "no such file" "$cad" candidates --image nothere.nrrd --out x.csv
expect_error "not DICOM" 1 "no DICOM" "$cad" candidates --dicom ph --out x.csv
expect_error "growth above seed" 2 "growth" "$cad" candidates --image ph/volume.nrrd --out x.csv --growth-si 0.95
expect_error "seed SI > 1" 2 "seed-si" "$cad" candidates --image ph/volume.nrrd --out x.csv --seed-si 1.5
expect_error "empty curvedness range" 2 "curvedness" "$cad" candidates --image ph/volume.nrrd --out x.csv --min-cv 0.5 --max-cv 0.2
expect_error "air above iso" 2 "--air" "$cad" candidates --image ph/volume.nrrd --out x.csv --air -500
expect_error "sigma 0" 2 "sigma" "$cad" candidates --image ph/volume.nrrd --out x.csv --sigma 0
expect_error "unknown option" 2 "unknown option" "$cad" candidates --image ph/volume.nrrd --out x.csv --bogus
check "no output after errors" "$([ ! -e x.csv ]; echo $?)"
expect_error "unwritable output" 1 "cannot write" "$cad" candidates --image ph/volume.nrrd --out no/such/dir/x.csv
check "no temporary files left" "$(! ls -a | grep -q '\.tmp'; echo $?)"

cli_finish "candidates cli"

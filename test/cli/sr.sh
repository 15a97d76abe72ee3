#!/usr/bin/env bash
# detect --sr and sr-read: the Colon CAD SR and the TID 1500 report of an oblique, feet-first phantom series carry
# every mark of marks.json (point within 0.01 mm in the series' frame of reference, score within 0.1 %), read back
# by polyp-cad sr-read and by pydicom; the marks meet the phantom's polyps; DCMTK's dsrdump parses both reports and
# dicom3tools' dciodvfy finds no error in the Comprehensive 3D SR; bad input is one line and writes nothing.
# usage: sr.sh POLYP_CAD MAKE_OBLIQUE_SERIES WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 oblique=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
cli_start "$work"

"$oblique" 1 feet-first 3 scan 2> oblique.log; check "oblique feet-first series" $?
"$cad" detect --dicom scan/dicom --out det --sr --quiet --render none > /dev/null; check "detect --sr runs" $?
[ -s det/colon-cad-sr.dcm ] && [ -s det/measurement-report.dcm ]; check "both reports written" $?
$py - det/.polyp-cad-manifest.json <<'PY'; check "the manifest lists the reports" $?
import json, sys
entries = json.load(open(sys.argv[1]))["entries"]
sys.exit(0 if "colon-cad-sr.dcm" in entries and "measurement-report.dcm" in entries else 1)
PY
$py - det/marks.json scan/dicom <<'PY'; check "marks.json: frame of reference of the series, marks found" $?
import json, sys, glob, pydicom
marks = json.load(open(sys.argv[1]))
first = pydicom.dcmread(sorted(glob.glob(sys.argv[2] + "/*"))[0], stop_before_pixels=True)
assert marks["frame_of_reference_uid"] == first.FrameOfReferenceUID, marks["frame_of_reference_uid"]
assert first.PatientPosition == "FFP" and abs(first.ImageOrientationPatient[0]) < 0.99, "not oblique feet-first"
assert len(marks["marks"]) > 0
PY

for r in colon-cad-sr measurement-report; do
  "$cad" sr-read det/$r.dcm > $r.json; check "sr-read $r" $?
  dsrdump det/$r.dcm > $r.dump 2> $r.dump.err && grep -q "Polyp of colon" $r.dump; check "dsrdump parses $r" $?
done
$py "$here/sr_check.py" det/marks.json colon-cad-sr.json measurement-report.json; check "sr-read: every mark back" $?
$py "$here/sr_check.py" --pydicom det/marks.json det/colon-cad-sr.dcm det/measurement-report.dcm
check "pydicom: every mark back" $?
$py - colon-cad-sr.json measurement-report.json scan/dicom <<'PY'; check "reports: classes, templates, references" $?
import json, sys, glob, pydicom
colon, tid1500 = (json.load(open(p)) for p in sys.argv[1:3])
slices = [pydicom.dcmread(f, stop_before_pixels=True) for f in sorted(glob.glob(sys.argv[3] + "/*"))]
uids = {s.SOPInstanceUID for s in slices}
assert colon["sop_class_uid"] == "1.2.840.10008.5.1.4.1.1.88.69" and colon["template"] == "4120", colon["template"]
assert tid1500["sop_class_uid"] == "1.2.840.10008.5.1.4.1.1.88.34" and tid1500["template"] == "1500"
for r in (colon, tid1500):
    assert r["modality"] == "SR" and r["manufacturer"] == "LinesOfCurvature" and r["software_versions"], r
    assert r["study_instance_uid"] == slices[0].StudyInstanceUID
    assert r["series_instance_uid"] != slices[0].SeriesInstanceUID
    assert r["frame_of_reference_uid"] == slices[0].FrameOfReferenceUID
    assert set(r["evidence_instances"]) == uids, "evidence"
    assert all(f["finding"]["value"] == "68496003" and f["tracking_uid"] for f in r["findings"])
assert sorted(tid1500["image_references"]) == sorted(uids), "image library"
assert [f["tracking_uid"] for f in colon["findings"]] == [f["tracking_uid"] for f in tid1500["findings"]]
PY
$py - det/marks.json scan/truth.json <<'PY'; check "marks meet the phantom's polyps in the series' frame" $?
import json, math, sys
marks = json.load(open(sys.argv[1]))["marks"]
polyps = json.load(open(sys.argv[2]))["polyps"]
found = [p for p in polyps if any(math.dist(m["position"], p["centre"]) <= max(p["diameter"], 5.0) for m in marks)]
print("polyps met by a mark: %d of %d" % (len(found), len(polyps)))
sys.exit(0 if found else 1)
PY
if command -v dciodvfy > /dev/null; then
  dciodvfy det/measurement-report.dcm > dciodvfy.txt 2>&1
  ! grep -E "^(Error|Warning)" dciodvfy.txt; check "dciodvfy: no error or warning in the Comprehensive 3D SR" $?
  dciodvfy det/colon-cad-sr.dcm > dciodvfy-colon.txt 2>&1
  grep -q "Information Object Not found" dciodvfy-colon.txt && [ "$(grep -c -E '^(Error|Warning)' dciodvfy-colon.txt)" -eq 1 ]
  check "dciodvfy: the Colon CAD SR IOD is unknown to it, nothing else reported" $?
fi

# Without --sr nothing DICOM is written.
"$cad" detect --dicom scan/dicom --out plain --quiet --render none > /dev/null && [ ! -e plain/colon-cad-sr.dcm ]
check "no reports without --sr" $?

# Bad input: one line, exit status, nothing written.
mkdir nofor && cp scan/dicom/* nofor/ && dcmodify -q -nb -ea "(0020,0052)" nofor/* 2> /dev/null
expect_error "series without frame of reference" 1 "no Frame of Reference UID" \
  "$cad" detect --dicom nofor --out bad1 --sr --quiet --render none
check "nothing written for it" "$([ ! -e bad1 ] && ! ls -a | grep -q '\.bad1\.tmp'; echo $?)"
mkdir mr && cp scan/dicom/* mr/ && dcmodify -q -nb -m "(0008,0060)=MR" mr/* 2> /dev/null
expect_error "a series that is not CT" 1 "no CT series" "$cad" detect --dicom mr --out bad2 --sr --quiet --render none
series=$($py -c "import pydicom,glob; print(pydicom.dcmread(sorted(glob.glob('mr/*'))[0]).SeriesInstanceUID)")
expect_error "a series that is not CT, named" 1 "is MR, not CT" \
  "$cad" detect --dicom mr --series "$series" --out bad3 --sr --quiet --render none
check "nothing written for them" "$([ ! -e bad2 ] && [ ! -e bad3 ]; echo $?)"
"$cad" phantom --out nrrd --seed 2 --size 100,100,80 --spacing 1.6,1.6,2 --polyps 1 --format nrrd > /dev/null 2>&1
expect_error "not a DICOM series" 1 "not a DICOM series" \
  "$cad" detect --image nrrd/volume.nrrd --out bad4 --sr --quiet --render none
expect_error "paper scoring" 2 "needs --scoring logistic" \
  "$cad" detect --dicom scan/dicom --out bad5 --sr --scoring paper --quiet
expect_error "--device-serial without --sr" 2 "is for the reports" \
  "$cad" detect --dicom scan/dicom --out bad6 --device-serial X --quiet
first=$(ls scan/dicom | head -1)
expect_error "sr-read on a CT slice" 1 "not a DICOM structured report" "$cad" sr-read "scan/dicom/$first"
expect_error "sr-read on a missing file" 1 "not a DICOM file" "$cad" sr-read nothere.dcm
expect_error "sr-read without a file" 2 "--sr" "$cad" sr-read
cli_finish "sr"

#!/usr/bin/env bash
# Doubtful inputs refused or warned about on one line, never turned into a silent wrong answer: a NaN voxel, a
# series too thin for the derivative kernels, stored values without their rescale, a volume of nothing but air or
# of nothing but tissue, and a block of metal (32767 HU) on a polyp.
# usage: input-checks.sh POLYP_CAD MAKE_TEST_VOLUME WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 make=$2 work=$3
cli_start "$3"
"$cad" phantom --out scan --seed 4 --size 200,200,120 --polyps 3 --format nrrd > /dev/null; check "phantom" $?
read -r px py pz < <(python3 -c "import json; p=json.load(open('scan/truth.json'))['polyps'][0]['centre']; print(*p)")

"$make" nan scan/volume.nrrd nan.nrrd "$px" "$py" "$pz"
expect_error "NaN voxel refused" 1 "NaN or infinite (the first at voxel" "$cad" detect --image nan.nrrd --out o1 --quiet
check "no folder after the NaN" "$([ ! -e o1 ]; echo $?)"
expect_error "NaN voxel, candidates" 1 "NaN or infinite" "$cad" candidates --image nan.nrrd --out o1.csv

"$make" slices scan/volume.nrrd thin.nrrd 5
expect_error "five slices too thin" 1 "too thin to analyse: 5 slices" "$cad" detect --image thin.nrrd --out o2 --quiet
"$make" slices scan/volume.nrrd two.nrrd 2
expect_error "two slices too thin" 1 "too thin to analyse: 2 slices" "$cad" detect --image two.nrrd --out o2 --quiet

"$make" unrescaled scan/volume.nrrd raw.nrrd
expect_error "values without their rescale" 1 "RescaleIntercept" "$cad" detect --image raw.nrrd --out o3 --quiet
"$make" constant scan/volume.nrrd air.nrrd -1000
expect_error "all air" 1 "nothing but air" "$cad" detect --image air.nrrd --out o4 --quiet
"$make" constant scan/volume.nrrd tissue.nrrd 40
expect_error "all tissue" 1 "no air in the volume" "$cad" detect --image tissue.nrrd --out o5 --quiet

# Metal on the first polyp: its candidate is dropped and said so; no mark lies on the metal.
"$cad" detect --image scan/volume.nrrd --out plain --quiet --render none > /dev/null; check "plain detect" $?
"$make" metal scan/volume.nrrd metal.nrrd "$px" "$py" "$pz"
"$cad" detect --image metal.nrrd --out metal --quiet --render none > /dev/null 2> metal.err; check "metal detect runs" $?
grep -q "warning: .* at or above 3000 HU (metal or saturated data; .*candidate.* touching them dropped" metal.err
check "metal: one warning line" $?
python3 - "$px" "$py" "$pz" << 'PY'
import json, math, sys
c = [float(x) for x in sys.argv[1:4]]
summary = json.load(open("metal/summary.json"))["input"]
marks = json.load(open("metal/marks.json"))["marks"]
plain = json.load(open("plain/summary.json"))["input"]
near = [m for m in marks if math.dist(m["position"], c) < 5.0]
ok = summary["dense_voxels"] > 0 and summary["candidates_dropped_on_dense_material"] >= 1 and not near \
    and plain["dense_voxels"] == 0 and summary["maximum_hu"] >= 32767
sys.exit(0 if ok else 1)
PY
check "metal: counted, its candidate dropped, no mark on it" $?
# DICOM series: a CD layout (DICOMDIR beside nested folders) is searched; a series without PixelSpacing is refused
# (a spacing of 1 mm would misplace every mark); a single slice file given to --dicom names the folder to give.
"$cad" phantom --out dscan --seed 4 --size 160,160,100 --polyps 2 --format dicom > /dev/null; check "DICOM phantom" $?
mkdir -p cd/DICOM/ST000001/SE000001 && cp dscan/dicom/* cd/DICOM/ST000001/SE000001/ && printf 'index' > cd/DICOMDIR
"$cad" candidates --dicom cd --out cd.csv > cd.out 2> cd.err; check "CD layout read" $?
grep -q "a DICOMDIR and no files at the top: searched 3 sub-folder(s), 100 file(s) found" cd.err
check "CD layout: the search is reported" $?
"$cad" candidates --dicom dscan/dicom --out flat.csv > /dev/null 2>&1 && cmp -s cd.csv flat.csv
check "CD layout: the same candidates as the plain folder" $?
mkdir -p empty/a/b; expect_error "nested folders without files" 1 "nor do its sub-folders" "$cad" detect --dicom empty \
  --out o6 --quiet
cp -r dscan/dicom nospacing && dcmodify -nb -ie -e "(0028,0030)" nospacing/IM00007.dcm > /dev/null 2>&1
expect_error "no PixelSpacing" 1 "1 of 100 file(s) have no valid PixelSpacing (0028,0030)" "$cad" detect --dicom nospacing \
  --out o7 --quiet
check "no folder without PixelSpacing" "$([ ! -e o7 ]; echo $?)"
expect_error "a single slice to --dicom" 2 "is a file: give the folder holding the series' files (dscan/dicom)" \
  "$cad" detect --dicom dscan/dicom/IM00001.dcm --out o8 --quiet
# A 12-bit lossy JPEG series (DCMTK's dcmcjpeg, extended process): read without GDCM's codec notes on stderr.
mkdir -p jpeg12 && for f in dscan/dicom/*.dcm; do dcmcjpeg +ee "$f" "jpeg12/$(basename "$f")" || break; done
"$cad" candidates --dicom jpeg12 --out jpeg12.csv > /dev/null 2> jpeg12.err; check "12-bit JPEG series read" $?
check "no codec notes on stderr" "$(! grep -q "Unsupported JPEG data precision" jpeg12.err; echo $?)"
cli_finish "input checks"

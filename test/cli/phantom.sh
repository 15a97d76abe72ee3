#!/usr/bin/env bash
# polyp-cad phantom from the command line: DICOM and NRRD output with truth.json, the same scan for a
# seed, the DICOM series read back by another command, and bad inputs (one-line message, non-zero exit).
# usage: phantom.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 work=$2
cli_start "$2"
small="--size 184,184,150 --polyps 3"

"$cad" phantom --out d1 --seed 5 $small 2> log.txt; check "dicom runs" $?
check "one file per slice" "$([ "$(ls d1/dicom | wc -l)" -eq 150 ]; echo $?)"
check "truth lists 3 polyps" "$([ "$(grep -o '"shape"' d1/truth.json | wc -l)" -eq 3 ]; echo $?)"
check "truth lists mimics" "$(grep -q '"kind": "tagged_stool"' d1/truth.json; echo $?)"
"$cad" phantom --out d2 --seed 5 $small --format nrrd 2> /dev/null; check "nrrd runs" $?
"$cad" phantom --out d3 --seed 5 $small --format nrrd 2> /dev/null
check "same seed, same volume" "$(cmp -s d2/volume.nrrd d3/volume.nrrd; echo $?)"
check "same seed, same truth" "$(cmp -s d1/truth.json d2/truth.json; echo $?)"
"$cad" phantom --out d4 --seed 6 $small --format nrrd 2> /dev/null
check "another seed, another volume" "$(! cmp -s d2/volume.nrrd d4/volume.nrrd; echo $?)"

"$cad" phantom --out d5 --seed 5 $small --format nrrd --fluid 12 2> /dev/null; check "fluid runs" $?
check "fluid level in the truth" "$(grep -q '"fluid_level_y": [-0-9]' d5/truth.json && grep -q '"fluid_level_y": null' d2/truth.json; echo $?)"

# The series is read by another command (--dicom) at the polyps' centres.
python3 -c "
import json
t = json.load(open('d1/truth.json'))
print('x,y,z')
for p in t['polyps']: print(','.join(str(c) for c in p['centre']))" > centres.csv
"$cad" curvature --dicom d1/dicom --points centres.csv --out curv.csv 2> curv.err; check "curvature --dicom runs" $?
check "no reader messages on a clean series" "$([ ! -s curv.err ]; echo $?)"
check "an answer per polyp" "$([ "$(tail -n +2 curv.csv | grep -c ',ok$\|,umbilic$')" -eq 3 ]; echo $?)"

# Writing again replaces the series, leaving no temporary folder.
"$cad" phantom --out d1 --seed 7 $small 2> /dev/null; check "rewrite runs" $?
check "still one file per slice" "$([ "$(ls d1/dicom | wc -l)" -eq 150 ]; echo $?)"
check "no temporary left" "$(! ls -d d1/dicom.tmp-* > /dev/null 2>&1; echo $?)"

# The randomized family: strata listed one a line, the conditions in the truth, the same scan for a seed.
"$cad" phantom --list-strata > strata.txt; check "list-strata runs" $?
check "one line per stratum" "$([ "$(wc -l < strata.txt)" -ge 12 ] && grep -q '^low-dose ' strata.txt && grep -q '^any ' strata.txt; echo $?)"
fam="--randomize --max-voxels 4 --format nrrd"
"$cad" phantom --out f1 --seed 3 --stratum coronal $fam 2> f1.log; check "randomized coronal runs" $?
"$cad" phantom --out f2 --seed 3 --stratum coronal $fam 2> /dev/null
check "randomized: same seed, same volume" "$(cmp -s f1/volume.nrrd f2/volume.nrrd && cmp -s f1/truth.json f2/truth.json; echo $?)"
python3 -c "
import json, sys
t = json.load(open('f1/truth.json'))
c = t['conditions']
assert t['stratum'] == 'coronal' and c['plane'] == 'coronal', 'stratum'
assert t['direction'] == [1, 0, 0, 0, 0, 1, 0, -1, 0], t['direction']
for key in ('noise_hu', 'noise_kind', 'psf_fwhm_mm', 'kernel', 'spacing_mm', 'slice_thickness_mm', 'prone', 'feet_first',
            'lumen_radius_mm', 'fold_height_mm', 'polyps', 'stool', 'rectal_tube_open', 'generator_version'):
    assert key in c, key
assert len(t['polyps']) >= 2
" 2> py.err; check "randomized truth has the conditions and the coronal direction" $?
python3 -c "
import re
head = open('f1/volume.nrrd', 'rb').read(4000).split(b'\\n\\n')[0].decode()
line = [l for l in head.splitlines() if l.startswith('space directions:')][0]
axes = [[float(x) for x in v.split(',')] for v in re.findall(r'\\(([^)]*)\\)', line)]
unit = [[round(x / max(abs(y) for y in a)) for x in a] for a in axes]
assert unit == [[1, 0, 0], [0, 0, -1], [0, 1, 0]], unit
" 2>> py.err
check "nrrd keeps the coronal direction" $?
"$cad" phantom --out f3 --seed 4 --stratum any $fam 2> /dev/null; check "stratum any runs" $?
check "any draws a named stratum" "$(grep -q '"stratum": "any"' f3/truth.json; [ $? -ne 0 ]; echo $?)"
"$cad" phantom --out f4 --seed 5 --stratum prone --randomize --max-voxels 3 2> /dev/null; check "randomized DICOM runs" $?
python3 -c "
import json
t = json.load(open('f4/truth.json'))
print('x,y,z')
for p in t['polyps']: print(','.join(str(c) for c in p['centre']))" > fcentres.csv
"$cad" curvature --dicom f4/dicom --points fcentres.csv --out fcurv.csv 2> fcurv.err; check "randomized DICOM is read back" $?
check "an answer per polyp of the randomized scan" "$([ "$(tail -n +2 fcurv.csv | wc -l)" -eq "$(tail -n +2 fcentres.csv | wc -l)" ]; echo $?)"
expect_error "unknown stratum" 2 "unknown --stratum" "$cad" phantom --out x --randomize --stratum noisy
expect_error "stratum without randomize" 2 "needs --randomize" "$cad" phantom --out x --stratum prone
expect_error "voxel budget" 2 "max-voxels" "$cad" phantom --out x --randomize --max-voxels 0.1

expect_error "no --out" 2 "out" "$cad" phantom $small
expect_error "bad size" 2 "size" "$cad" phantom --out x --size 4,4
expect_error "bad spacing" 2 "spacing" "$cad" phantom --out x --spacing 0,0.7,1
expect_error "bad format" 2 "dicom|nrrd" "$cad" phantom --out x --format jpeg
expect_error "too many polyps" 2 "polyps" "$cad" phantom --out x --polyps 1000
expect_error "negative noise" 2 "noise" "$cad" phantom --out x --noise -3
expect_error "fluid too deep" 2 "fluid" "$cad" phantom --out x --fluid 100
expect_error "volume too small" 1 "too small" "$cad" phantom --out x --size 64,64,64
expect_error "crowded" 1 "cannot place" "$cad" phantom --out x --size 184,184,150 --polyps 90
touch afile
expect_error "out is a file" 1 "cannot create" "$cad" phantom --out afile $small
mkdir -p junk && echo hello > junk/notes.txt
expect_error "folder without DICOM" 1 "no DICOM files" "$cad" curvature --dicom junk --points centres.csv

# A file system that takes no more files (40 inodes, a series of 120 slices): one line, no abort (GDCM
# asserts when it cannot open a slice file; ITK's GDCMImageIO opens it first and throws), nothing left
# behind.  Needs permission to mount a tmpfs.
mkdir -p small-fs
if mount -t tmpfs -o size=64m,nr_inodes=40 tmpfs small-fs 2> /dev/null; then
  expect_error "DICOM series on a file system without inodes" 1 "No space left" \
    "$cad" phantom --out small-fs/scan --size 200,200,120 --polyps 2
  [ -z "$(ls -A small-fs/scan 2> /dev/null | grep -v truth.json)" ]
  check "no half-written series on the full file system" $?
  umount small-fs
else
  echo "  (no permission to mount a tmpfs: the full-file-system case is not run)"
fi

cli_finish "phantom cli"

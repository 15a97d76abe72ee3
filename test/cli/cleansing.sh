#!/usr/bin/env bash
# Electronic cleansing from the command line: a tagged phantom of the stratum "fluid" (DICOM) is cleansed by detect
# (auto, the default) and summary.json says how much; --cleansing off leaves it; its dry twin (phantom --dry) has
# the same polyps without the fluid; candidates takes the option
# too; an untagged twin (phantom --untagged) gives byte-identical results with auto and off; bad requests get one
# line.
# usage: cleansing.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
cli_start "$2"
py=$(command -v /usr/bin/python3 || command -v python3)
json() { $py -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }

"$cad" phantom --randomize --stratum fluid --seed 41 --max-voxels 4 --out wet > /dev/null 2>&1
check "fluid phantom" $?
json wet/truth.json "d['conditions']['fluid_depth_mm'] >= 5 and 300 <= d['conditions']['fluid_hu'] <= 1000 and
  d['fluid_level_y'] is not None and all(p['fluid'] in ('under', 'at', 'above') for p in d['polyps'])"
check "truth.json: the pool, its level and where each polyp lies" $?
"$cad" phantom --randomize --stratum fluid --seed 41 --max-voxels 4 --dry --out dry > /dev/null 2>&1
check "dry twin" $?
json dry/truth.json "d['conditions']['fluid_depth_mm'] == 0 and d['fluid_level_y'] is None and
  all(p['fluid'] == 'dry' for p in d['polyps'])"
check "dry twin: no fluid, the same polyps" $?
$py - <<PY
import json, sys
w = json.load(open('wet/truth.json')); d = json.load(open('dry/truth.json'))
sys.exit(0 if [p['centre'] for p in w['polyps']] == [p['centre'] for p in d['polyps']] else 1)
PY
check "dry twin: polyps at the same places" $?

"$cad" detect --dicom wet/dicom --out on --render none --quiet 2> on.err
check "detect on the tagged scan" $?
json on/summary.json "d['cleansing']['mode'] == 'auto' and d['cleansing']['ran'] and
  d['cleansing']['cleansed_volume_ml'] > 1 and d['cleansing']['tagged_bodies_cleansed'] >= 1 and
  0.3 < d['cleansing']['blur_sigma_mm'] < 3 and d['seconds']['cleansing'] > 0"
check "summary.json: the volume cleansed" $?
grep -q "cleansed .* mL of tagged material" on.err; check "detect says what it cleansed" $?
"$cad" detect --dicom wet/dicom --out off --cleansing off --render none --quiet
check "detect --cleansing off" $?
json off/summary.json "d['cleansing']['mode'] == 'off' and not d['cleansing']['ran'] and
  d['cleansing']['cleansed_volume_ml'] == 0"
check "summary.json: nothing cleansed with off" $?

"$cad" phantom --randomize --stratum fluid --seed 41 --max-voxels 4 --untagged --out plain > /dev/null 2>&1
check "untagged twin" $?
json plain/truth.json "all(m['kind'] != 'tagged_stool' for m in d['mimics']) and d['fluid_level_y'] is None"
check "untagged twin: no tagged stool, no fluid" $?
"$cad" detect --dicom plain/dicom --out plain-auto --render none --quiet 2> plain-auto.err && \
  "$cad" detect --dicom plain/dicom --out plain-off --cleansing off --render none --quiet
check "detect on the untagged twin" $?
cmp -s plain-auto/candidates.csv plain-off/candidates.csv
check "no tagging: candidates.csv byte-identical with auto and off" $?
cmp -s plain-auto/marks.json plain-off/marks.json; check "no tagging: marks.json byte-identical with auto and off" $?
json plain-auto/summary.json "d['cleansing']['ran'] and d['cleansing']['cleansed_voxels'] == 0"
check "no tagging: auto looked and cleansed nothing" $?
"$cad" detect --dicom plain/dicom --out plain-on --cleansing on --render none --quiet 2> plain-on.err
grep -q "warning: cleansing on, but no tagged material" plain-on.err; check "cleansing on without tagging: a warning" $?

"$cad" candidates --dicom wet/dicom --out cand-on.csv 2> cand.err && \
  "$cad" candidates --dicom wet/dicom --out cand-off.csv --cleansing off 2> /dev/null
check "candidates with and without cleansing" $?
grep -q "cleansed .* mL of tagged material)" cand.err; check "candidates says what it cleansed in its summary line" $?

expect_error "--cleansing sometimes" 2 "cleansing" "$cad" detect --dicom wet/dicom --out bad --cleansing sometimes
expect_error "--dry without --randomize" 2 "--dry needs --randomize" "$cad" phantom --dry --out bad2
expect_error "--untagged without --randomize" 2 "--untagged needs --randomize" "$cad" phantom --untagged --out bad2
[ ! -e bad ] && [ ! -e bad2 ]; check "nothing written on a bad request" $?
cli_finish cleansing

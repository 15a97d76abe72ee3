#!/usr/bin/env bash
# The output policy of polyp-cad: no output may be, contain or lie inside an input; a result folder carries
# a manifest, and only the files it lists are ever replaced; a folder holding other files, or the result of
# another series (cohort, command), is written only with --force, and then every other file stays byte for
# byte; temporaries of dead processes beside a target are removed with a note, those of live ones kept.
# detect, study and phantom (result folders) and candidates, curvature, streamlines, compare (single files).
# Each refusal: one line on standard error, exit 2 (an output that overlaps an input) or 1 (what is on disk).
# usage: output-policy.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
cli_start "$2"
json() { python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }
# snapshot DIR: every path under DIR (folders too) and a checksum of every file: equal snapshots mean not
# one byte was lost, changed or added.
snapshot() { (cd "$1" && find . | LC_ALL=C sort && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum); }
same() { [ "$(snapshot "$1")" = "$2" ]; }
# A process id that is not alive: a child that has ended (and been waited for).
sh -c 'exit 0' &
dead=$!
wait "$dead"
small="--size 96,96,70 --spacing 1.6,1.6,2 --polyps 2"
run() { "$cad" detect --quiet --render none "$@"; } # detect without renderings: fast, no display needed

"$cad" phantom --out scanA $small --seed 3 2> /dev/null; check "phantom A (DICOM)" $?
"$cad" phantom --out scanB $small --seed 4 2> /dev/null; check "phantom B (DICOM)" $?
"$cad" phantom --out scanN $small --seed 5 --format nrrd 2> /dev/null; check "phantom N (NRRD)" $?
json scanA/.polyp-cad-manifest.json "d['command'] == 'phantom' and 'dicom/IM00001.dcm' in d['entries'] and \
'truth.json' in d['entries'] and d['complete']"
check "phantom: manifest lists the series and truth.json" $?

# --- detect: never into, above or inside its input -------------------------------------------------------
mkdir -p input && cp -r scanA input/scan
before=$(snapshot input)
expect_error "detect --out the input folder" 2 "is the input" run --dicom input/scan/dicom --out input/scan/dicom
expect_error "detect --out its parent" 2 "contains the input" run --dicom input/scan/dicom --out input/scan
expect_error "detect --out two folders up" 2 "contains the input" run --dicom input/scan/dicom --out input
expect_error "detect --out the working folder" 2 "contains the input" run --dicom input/scan/dicom --out .
expect_error "detect --out inside the input" 2 "lies inside" run --dicom input/scan/dicom --out input/scan/dicom/r
ln -s input/scan/dicom link
expect_error "detect --out the input through a link" 2 "is the input" run --dicom link --out input/scan/dicom
expect_error "detect --image DIR --out DIR/.." 2 "contains the input" run --image input/scan/dicom --out input/scan
cp scanN/volume.nrrd input/volume.nrrd
before=$(snapshot input)
expect_error "detect --out the input file" 2 "is the input" run --image input/volume.nrrd --out input/volume.nrrd
expect_error "detect --out the folder of the input file" 2 "contains the input" run --image input/volume.nrrd --out input
expect_error "detect --out the folder of --model" 2 "contains the input" \
  run --image scanN/volume.nrrd --out input --model input/volume.nrrd
same input "$before"; check "detect refusals: every input byte is still there" $?

# --- detect: a folder holding other files ----------------------------------------------------------------
mkdir -p decoy/reports
echo "the radiologist's notes" > decoy/notes.txt
head -c 5000 /dev/urandom > decoy/reports/report.pdf
decoyBefore=$(snapshot decoy)
decoySums=$(cd decoy && sha256sum notes.txt reports/report.pdf)
expect_error "detect into a folder with other files" 1 "did not write" run --dicom scanA/dicom --out decoy
same decoy "$decoyBefore"; check "refused: the folder is as it was" $?
run --dicom scanA/dicom --out decoy --force > /dev/null 2> err.txt; check "--force into it runs" $?
for f in candidates.csv marks.json streamlines.vtp summary.json .polyp-cad-manifest.json; do
  [ -s "decoy/$f" ] || { echo "  no decoy/$f"; false; }
done
check "--force: the result is written" $?
[ "$(cd decoy && sha256sum notes.txt reports/report.pdf)" = "$decoySums" ]
check "--force: notes.txt and reports/report.pdf byte for byte" $?
json decoy/.polyp-cad-manifest.json "sorted(d['entries']) == ['candidates.csv', 'marks.json', 'streamlines.vtp', 'summary.json']"
check "the manifest lists the program's files only" $?
run --dicom scanA/dicom --out decoy --force > /dev/null; check "--force again" $?
[ "$(cd decoy && sha256sum notes.txt reports/report.pdf)" = "$decoySums" ] && [ "$(ls -A decoy/reports)" = report.pdf ]
check "--force again: the other files stay" $?

# --- detect: the result of another series ----------------------------------------------------------------
run --dicom scanA/dicom --out res > /dev/null; check "detect A into res" $?
json res/.polyp-cad-manifest.json "d['program'] == 'polyp-cad' and d['command'] == 'detect' and d['version'] != '' \
and d['input'] == '$(realpath scanA/dicom)' and d['command_line'][:3] == ['detect', '--quiet', '--render']"
check "manifest: program, version, command, command line, canonical input" $?
python3 - << 'PY'
import json, os, sys
m = json.load(open("res/.polyp-cad-manifest.json"))
marks = json.load(open("res/marks.json"))
if m["series_instance_uid"] != marks["series_instance_uid"] or m["study_instance_uid"] != marks["study_instance_uid"] \
        or not m["series_instance_uid"]:
    sys.exit("the manifest's UIDs are not those of the series")
present = sorted(n for n in os.listdir("res") if n != ".polyp-cad-manifest.json")
if present != sorted(m["entries"]):
    sys.exit("entries %s, folder %s" % (m["entries"], present))
PY
check "manifest: the series' UIDs, every file written" $?
run --dicom scanA/dicom --out res > /dev/null; check "the same series again: replaced without --force" $?
resBefore=$(snapshot res)
expect_error "another series into res" 1 "holds the result of polyp-cad detect on series" run --dicom scanB/dicom --out res
same res "$resBefore"; check "refused: A's result is as it was" $?
expect_error "an NRRD scan into res" 1 "holds the result of" run --image scanN/volume.nrrd --out res
run --dicom scanB/dicom --out res --force > /dev/null; check "another series with --force" $?
json res/.polyp-cad-manifest.json "d['series_instance_uid'] == json.load(open('res/marks.json'))['series_instance_uid'] and \
d['input'] == '$(realpath scanB/dicom)'"
check "--force: B's result and manifest" $?

# --- detect: stale temporaries ---------------------------------------------------------------------------
mkdir ".res.tmp.$dead" ".res.tmp.$$" ".res.tmp.$dead.bak" ".other.tmp.$dead"
echo half > ".res.tmp.$dead/candidates.csv"
touch ".res.tmp.$dead.3"
run --dicom scanB/dicom --out res > /dev/null 2> err.txt; check "detect with stale temporaries beside res" $?
[ ! -e ".res.tmp.$dead" ] && [ ! -e ".res.tmp.$dead.3" ]; check "the dead process's temporaries are gone" $?
[ -d ".res.tmp.$$" ] && [ -d ".res.tmp.$dead.bak" ] && [ -d ".other.tmp.$dead" ]
check "a live process's temporary and other names are kept" $?
[ "$(grep -c "removed .*\.res\.tmp\.$dead.*no longer running" err.txt)" -eq 2 ] && [ "$(wc -l < err.txt)" -eq 2 ]
check "one note per removed temporary ($(tr '\n' '|' < err.txt))" $?
rm -rf ".res.tmp.$$" ".res.tmp.$dead.bak" ".other.tmp.$dead"

# --- study -----------------------------------------------------------------------------------------------
mkdir -p cohort cohort2
"$cad" phantom --out cohort/s1 $small --seed 6 --format nrrd 2> /dev/null &&
  "$cad" phantom --out cohort/s2 $small --seed 7 --format nrrd 2> /dev/null &&
  cp -r cohort/s1 cohort2/s1
check "cohorts" $?
study() { "$cad" study --quiet --render none "$@"; }
cohortBefore=$(snapshot cohort)
expect_error "study --out the cohort" 2 "is the input" study --cohort cohort --out cohort
expect_error "study --out inside the cohort" 2 "lies inside" study --cohort cohort --out cohort/s1
expect_error "study --out above the cohort" 2 "contains the input" study --cohort cohort --out .
expect_error "study --train-model inside the cohort" 2 "lies inside" study --cohort cohort --out st --train-model cohort/m.json
expect_error "study --train-model inside --out" 2 "lies inside --out" study --cohort cohort --out st --train-model st/m.json
same cohort "$cohortBefore"; check "study refusals: the cohort is as it was" $?
cp -r decoy/reports sdecoy && echo keep > sdecoy/keep.txt
sdecoyBefore=$(snapshot sdecoy)
sdecoySums=$(cd sdecoy && sha256sum keep.txt report.pdf)
expect_error "study into a folder with other files" 1 "did not write" study --cohort cohort --out sdecoy
same sdecoy "$sdecoyBefore"; check "refused: the folder is as it was" $?
mkdir ".sdecoy.tmp.$dead" ".sdecoy.tmp.$$"
study --cohort cohort --out sdecoy --force > /dev/null 2> err.txt; check "study --force" $?
[ -s sdecoy/study.json ] && [ -s sdecoy/detect/s1/candidates.csv ] &&
  [ "$(cd sdecoy && sha256sum keep.txt report.pdf)" = "$sdecoySums" ]
check "study --force: the study written, the other files byte for byte" $?
[ ! -e ".sdecoy.tmp.$dead" ] && [ -d ".sdecoy.tmp.$$" ] && grep -q "removed .*\.sdecoy\.tmp\.$dead" err.txt
check "study: the dead process's temporary removed with a note, the live one's kept" $?
rm -rf ".sdecoy.tmp.$$"
json sdecoy/detect/s1/.polyp-cad-manifest.json "d['command'] == 'detect' and d['input'] == '$(realpath cohort/s1/volume.nrrd)'"
check "study: each scan's detect folder has its manifest" $?
study --cohort cohort --out st > /dev/null; check "study into st" $?
study --cohort cohort --out st > /dev/null; check "study again on the same cohort: replaced without --force" $?
stBefore=$(snapshot st)
expect_error "another cohort into st" 1 "holds the result of polyp-cad study on" study --cohort cohort2 --out st
expect_error "detect into a study folder" 1 "holds the result of polyp-cad study" run --image scanN/volume.nrrd --out st
same st "$stBefore"; check "refused: the study is as it was" $?
echo "my model" > model.json
expect_error "--train-model onto an existing file" 1 "exists" study --cohort cohort --out st2 --train-model model.json
[ "$(cat model.json)" = "my model" ] && [ ! -e st2 ]; check "refused: the file kept, no study folder" $?

# --- phantom ---------------------------------------------------------------------------------------------
mkdir -p pdecoy/detect && echo mine > pdecoy/detect/notes.txt
pdecoyBefore=$(snapshot pdecoy)
expect_error "phantom into a folder with other files" 1 "did not write" "$cad" phantom --out pdecoy $small
same pdecoy "$pdecoyBefore"; check "refused: the folder is as it was" $?
mkdir ".pdecoy.tmp.$dead" ".pdecoy.tmp.$$"
"$cad" phantom --out pdecoy $small --force 2> err.txt; check "phantom --force" $?
[ "$(ls pdecoy/dicom | wc -l)" -eq 70 ] && [ -s pdecoy/truth.json ] && [ "$(cat pdecoy/detect/notes.txt)" = mine ]
check "phantom --force: the scan written, the other file kept" $?
[ ! -e ".pdecoy.tmp.$dead" ] && [ -d ".pdecoy.tmp.$$" ] && [ "$(grep -c "removed .*\.pdecoy\.tmp\.$dead" err.txt)" -eq 1 ]
check "phantom: the dead process's temporary removed with a note, the live one's kept" $?
rm -rf ".pdecoy.tmp.$$"
"$cad" phantom --out scanA $small --seed 8 --format nrrd 2> /dev/null; check "phantom over its own earlier scan" $?
[ -s scanA/volume.nrrd ] && [ ! -e scanA/dicom ] && json scanA/.polyp-cad-manifest.json "sorted(d['entries']) == ['truth.json', 'volume.nrrd']"
check "phantom over its own: the old series gone, the new volume listed" $?
resBefore=$(snapshot res)
expect_error "phantom into a detect folder" 1 "holds the result of polyp-cad detect" "$cad" phantom --out res $small
same res "$resBefore"; check "refused: the detect result is as it was" $?

# --- single-file outputs ---------------------------------------------------------------------------------
"$cad" candidates --image scanN/volume.nrrd --out c.csv 2> /dev/null; check "candidates into c.csv" $?
echo "user's table" > c.csv
expect_error "candidates onto an existing file" 1 "exists" "$cad" candidates --image scanN/volume.nrrd --out c.csv
[ "$(cat c.csv)" = "user's table" ]; check "refused: the file kept" $?
"$cad" candidates --image scanN/volume.nrrd --out c.csv --force 2> /dev/null && head -1 c.csv | grep -q '^id,x,y,z'
check "--force replaces it" $?
touch ".c2.csv.tmp.$dead.0" ".c2.csv.tmp.$$.0"
"$cad" candidates --image scanN/volume.nrrd --out c2.csv 2> err.txt; check "candidates with a stale temporary" $?
[ ! -e ".c2.csv.tmp.$dead.0" ] && [ -e ".c2.csv.tmp.$$.0" ] && [ "$(grep -c "removed .*\.c2\.csv\.tmp\.$dead\.0" err.txt)" -eq 1 ]
check "single file: the dead process's temporary removed with a note, the live one's kept" $?
rm -f ".c2.csv.tmp.$$.0"
before=$(snapshot input)
expect_error "candidates --out inside the DICOM folder" 2 "lies inside" "$cad" candidates --dicom input/scan/dicom --out input/scan/dicom/c.csv
expect_error "candidates --out the DICOM folder" 2 "is the input" "$cad" candidates --dicom input/scan/dicom --out input/scan/dicom
expect_error "candidates --out a slice of it" 2 "lies inside" "$cad" candidates --dicom input/scan/dicom --out input/scan/dicom/IM00001.dcm
expect_error "candidates --out the input file" 2 "is the input" "$cad" candidates --image input/volume.nrrd --out input/volume.nrrd
ln -s volume.nrrd input/alias.nrrd
expect_error "candidates --out a link to the input" 2 "is the input" "$cad" candidates --image input/volume.nrrd --out input/alias.nrrd
rm input/alias.nrrd
printf 'x,y,z\n0,0,0\n' > pts.csv
expect_error "curvature --out its --points" 2 "is the input" "$cad" curvature --image scanN/volume.nrrd --points pts.csv --out pts.csv
expect_error "compare --out its --centers" 2 "is the input" "$cad" compare --image scanN/volume.nrrd --centers pts.csv --out pts.csv
expect_error "streamlines --csv the same as --out" 2 "is also --out" \
  "$cad" streamlines --image scanN/volume.nrrd --center 0,0,0 --out l.vtp --csv l.vtp
expect_error "streamlines --out a folder" 1 "is a folder" "$cad" streamlines --image scanN/volume.nrrd --center 0,0,0 --out decoy.vtp --csv decoy
same input "$before" && [ "$(cat pts.csv)" = "$(printf 'x,y,z\n0,0,0')" ]; check "single-file refusals: the inputs are as they were" $?
! ls -a | grep -q "\.tmp\.$dead"; check "no temporary of a dead process left anywhere" $?

cli_finish "output policy cli"

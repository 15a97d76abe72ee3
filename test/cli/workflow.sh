#!/usr/bin/env bash
# The Snakemake cohort workflow (workflow/Snakefile): three phantom studies end to end on 2 cores (cohort report,
# QC records, the cohort study); one study's outputs deleted, then only that study is detected again; a dry run
# against the Slurm profile lists one detect job per study; a cohort sheet with a corrupt and a missing study
# finishes the good one and names both failures with their reasons; bad sheets get one line.
# usage: workflow.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
top=$(cd "$(dirname "$0")/../.." && pwd)
cli_start "$2"
py=$(command -v /usr/bin/python3 || command -v python3)
snake() { snakemake --snakefile "$top/workflow/Snakefile" --config polyp_cad="$cad" "$@"; }
# Jobs of a rule in a dry run's listing.
jobs_of() { grep -c "^rule $1:" "$2"; }

# --- three phantom studies, end to end --------------------------------------------------------------------------
mkdir demo && cd demo || exit 1
snake --cores 2 --config cohort=demo demo_studies=3 > run.log 2>&1
check "the demo cohort runs (3 phantom studies, --cores 2)" $?
grep -q "3 studies (3 evaluated, 0 for training); 3 ok, 0 failed" results/cohort-report.md
check "the cohort report: three studies ok" $?
$py - << 'PY'
import csv, json, sys
rows = list(csv.DictReader(open("results/cohort-report.csv")))
qc = [json.load(open("results/studies/%s/qc.json" % r["study"])) for r in rows]
study = json.load(open("results/study/study.json"))
ok = ([r["status"] for r in rows] == ["ok"] * 3 and all(q["lumen_found"] and q["candidates"] > 0 for q in qc)
      and all(q["provenance"]["polyp_cad"].startswith("polyp-cad ") and q["provenance"]["parameters"]["sigma_mm"] == 2
              and q["provenance"]["model"] for q in qc)
      and sum(int(r["candidates"]) for r in rows) == study["candidates"] and study["scans"] == 3)
sys.exit(0 if ok else 1)
PY
check "QC records with provenance; the cohort study ran on the three studies' candidates" $?
[ -s results/study/index.html ] && [ -s results/study/froc_6mm.csv ] && [ -s results/study/table.txt ] \
  && [ -s results/studies/demo-1/detect/colon-cad-sr.dcm ]
check "the study's FROC, table and HTML report; the structured reports beside each study's marks" $?

stamp() { stat -c %Y results/studies/demo-1/detect/candidates.csv results/studies/demo-3/detect/candidates.csv | tr '\n' ' '; }
before=$(stamp)
sleep 1
rm -rf results/studies/demo-2
snake --cores 2 --config cohort=demo demo_studies=3 -n > dry.log 2>&1
[ "$(jobs_of detect dry.log)" -eq 1 ] && grep -q "study=demo-2" dry.log && [ "$(jobs_of phantom dry.log)" -eq 0 ]
check "after one study's outputs (results/studies/demo-2) are deleted the dry run lists one detect job, that study's" $?
snake --cores 2 --config cohort=demo demo_studies=3 > rerun.log 2>&1
check "the rerun succeeds" $?
[ "$(stamp)" = "$before" ] && [ -s results/studies/demo-2/detect/candidates.csv ] && [ "$(grep -c '^rule detect:' rerun.log)" -eq 1 ]
check "only the deleted study was detected again" $?
cd ..

# --- the Slurm profile: a dry run lists one job per study --------------------------------------------------------
mkdir slurm && cd slurm || exit 1
snake -n --profile "$top/workflow/profiles/slurm" --config cohort=demo demo_studies=3 > dry.log 2>&1
check "dry run against the Slurm profile" $?
[ "$(jobs_of detect dry.log)" -eq 3 ] && [ "$(jobs_of phantom dry.log)" -eq 3 ] && [ "$(jobs_of qc dry.log)" -eq 3 ] \
  && [ "$(jobs_of study dry.log)" -eq 1 ]
check "... one phantom, detect and QC job per study and one study job" $?
cd ..

# --- faults: a corrupt and a missing study ------------------------------------------------------------------------
mkdir faults && cd faults || exit 1
mkdir -p site/corrupt/dicom
head -c 4096 /dev/urandom > site/corrupt/dicom/slice-001.dcm
cat > cohort.csv << EOF
# a good study, a corrupt one and one whose folder is not there
study_id,dicom,annotations,role
good,../demo/results/demo/demo-1/dicom,../demo/results/demo/demo-1/truth.json,test
corrupt,site/corrupt/dicom,../demo/results/demo/demo-1/truth.json,test
missing,site/missing/dicom,../demo/results/demo/demo-1/truth.json,test
EOF
snake --cores 2 --keep-going --config cohort=cohort.csv > run.log 2>&1
[ $? -ne 0 ]
check "a cohort with failing studies ends with an error" $?
[ -s results/studies/good/detect/candidates.csv ] && [ -s results/studies/good/qc.json ]
check "... after the good study is finished" $?
grep -q '^- \*\*corrupt\*\* (failed): polyp-cad detect: error: .*site/corrupt/dicom' results/cohort-report.md &&
  grep -q '^- \*\*missing\*\* (failed): polyp-cad detect: .*site/missing/dicom' results/cohort-report.md &&
  grep -q "The cohort study has not run" results/cohort-report.md
check "the cohort report names both failures with their reasons" $?
grep -q "^corrupt,test,failed,polyp-cad detect: error" results/cohort-report.csv
check "... and so does its CSV" $?
cd ..

# --- bad cohort sheets: one line, no job ----------------------------------------------------------------------
mkdir sheets && cd sheets || exit 1
bad_sheet() { # name, fragment, sheet text
  printf '%b' "$3" > sheet.csv
  snake --cores 1 -n --config cohort=sheet.csv > out.txt 2>&1
  local rc=$?
  [ $rc -ne 0 ] && grep -q -- "$2" out.txt && ! grep -q "^rule detect:" out.txt
  local ok=$?
  [ $ok -eq 0 ] || echo "  exit $rc: $(cat out.txt)"
  check "$1" $ok
}
bad_sheet "a sheet without the dicom column" "the header lacks dicom" 'study_id,folder\na,x\n'
bad_sheet "a study given twice" "study_id a is given twice" 'study_id,dicom\na,x\na,y\n'
bad_sheet "an unknown role (its line counted with the comment)" "line 3: role: 'validation' is not one of" '# a comment\nstudy_id,dicom,role\na,x,validation\n'
bad_sheet "a study id with a slash" "line 2: study_id: 'a/b' does not match" 'study_id,dicom\na/b,x\n'
bad_sheet "an empty sheet" "lists no study" 'study_id,dicom\n'
rm -f sheet.csv
snake --cores 1 -n --config cohort=nothing.csv > out.txt 2>&1
[ $? -ne 0 ] && grep -q "cohort sheet nothing.csv: no such file" out.txt
check "a sheet that is not there" $?
# Rows marked train: a model trained on them scores the test rows.
printf 'study_id,dicom,annotations,role\nt1,a,t1.csv,train\nt2,b,t2.csv,train\ne1,c,e1.csv,test\n' > sheet.csv
snake --cores 1 -n --config cohort=sheet.csv > out.txt 2>&1
[ "$(jobs_of train_model out.txt)" -eq 1 ] && [ "$(jobs_of study out.txt)" -eq 1 ] && [ "$(jobs_of detect out.txt)" -eq 3 ]
check "rows marked train: one training job before the study" $?
cd ..

cli_finish "workflow"

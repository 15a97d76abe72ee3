#!/usr/bin/env bash
# Crash-safe outputs and determinism of polyp-cad detect on a default-size phantom (320 x 320 x 200;
# 200 x 200 x 120 under the sanitizers, LOC_SANITIZER=1):
# - SIGTERM / SIGINT while detect runs: exit 143 / 130, one line, no temporary folder left, the output
#   folder absent (first run) or untouched (an existing result), or whole when the run had finished;
# - kills at a range of moments through the run: the folder is always absent or whole;
# - identical candidates.csv and marks.json for --threads 1 and --threads 2;
# - study killed mid-run: the study folder absent or whole; phantom killed while it writes a DICOM series:
#   no half series, no temporary folder;
# - --max-memory: a budget below what the scan needs is refused with a one-line message, no folder.
# usage: interrupt.sh POLYP_CAD WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1
cli_start "$2"
size=320,320,200
[ "${LOC_SANITIZER:-0}" = 1 ] && size=200,200,120

"$cad" phantom --out scan --seed 5 --size "$size" --format nrrd > /dev/null; check "phantom" $?

# kill_when TEMPORARY DELAY SIGNAL COMMAND...: starts COMMAND in the background, waits until it has made
# TEMPORARY (a path with %p for its process id) and then DELAY seconds, sends SIGNAL; sets rc to the exit
# status and msg to standard error.
kill_when() {
  local temporary=$1 delay=$2 signal=$3
  shift 3
  "$@" > /dev/null 2> kill-err.txt &
  local pid=$!
  for _ in $(seq 1 1200); do
    [ -d "${temporary//%p/$pid}" ] || ! kill -0 "$pid" 2> /dev/null && break
    sleep 0.02
  done
  sleep "$delay"
  kill "-$signal" "$pid" 2> /dev/null
  wait "$pid"
  rc=$?
  msg=$(cat kill-err.txt)
}
# Starts detect into $1, kills it with signal $3 $2 seconds after its temporary folder appears; further
# arguments go to detect.
interrupt() {
  local out=$1 delay=$2 signal=$3
  shift 3
  kill_when ".$out.tmp.%p" "$delay" "$signal" "$cad" detect --image scan/volume.nrrd --out "$out" --threads 2 --quiet "$@"
}
no_temporaries() { ! ls -a | grep -q '\.tmp\.'; }
# tally FOLDER WHAT WHOLE_COMMAND...: after a kill, FOLDER is either absent (and the run failed) or whole
# (WHOLE_COMMAND succeeds), and no temporary is left; counts absent / complete, sets bad on a failure.
tally() {
  local folder=$1 what=$2
  shift 2
  if [ -e "$folder" ]; then
    complete=$((complete + 1))
    "$@" || { bad=1; echo "  $what: a folder that is not whole"; }
  else
    absent=$((absent + 1))
    [ "$rc" -ne 0 ] || { bad=1; echo "  $what: exit 0 but no folder"; }
  fi
  no_temporaries || { bad=1; echo "  $what: temporary left"; }
}
study_whole() { [ -s study/study.json ] && [ -s study/index.html ]; }
whole() { # the folder holds every output, and the candidates are those of the reference run
  for f in candidates.csv marks.json streamlines.vtp summary.json; do [ -s "$1/$f" ] || return 1; done
  cmp -s "$1/candidates.csv" ref1/candidates.csv && python3 -c "import json; json.load(open('$1/marks.json'))"
}

# Reference runs; 1 and 2 threads give the same result.
"$cad" detect --image scan/volume.nrrd --out ref1 --threads 1 --quiet > /dev/null; check "detect, 1 thread" $?
"$cad" detect --image scan/volume.nrrd --out ref2 --threads 2 --quiet > /dev/null; check "detect, 2 threads" $?
cmp -s ref1/candidates.csv ref2/candidates.csv && cmp -s ref1/marks.json ref2/marks.json
check "identical candidates.csv and marks.json for 1 and 2 threads ($size)" $?
[ "$(wc -l < ref1/candidates.csv)" -gt 2 ]; check "the phantom gives candidates" $?

interrupt new1 1 TERM
[ "$rc" -eq 143 ] && [ "$(echo "$msg" | wc -l)" -eq 1 ] && echo "$msg" | grep -q "interrupted (SIGTERM)"
check "SIGTERM mid-run: exit 143, one line (exit $rc: $msg)" $?
[ ! -e new1 ] && no_temporaries; check "SIGTERM mid-run: no output folder, no temporary" $?

interrupt new2 1 INT
[ "$rc" -eq 130 ] && echo "$msg" | grep -q "interrupted (SIGINT)"; check "SIGINT mid-run: exit 130 (exit $rc)" $?
[ ! -e new2 ] && no_temporaries; check "SIGINT mid-run: no output folder, no temporary" $?

# An existing result survives an interrupted rerun unchanged (and the file beside it, kept by --force).
cp -r ref2 keep && echo marker > keep/marker
interrupt keep 1 TERM --force
[ "$rc" -eq 143 ] && [ -f keep/marker ] && cmp -s keep/candidates.csv ref2/candidates.csv &&
  cmp -s keep/marks.json ref2/marks.json && no_temporaries
check "interrupted rerun leaves the existing folder as it was (exit $rc)" $?

# Kills spread over the run (and after it): absent or whole, every time.
bad=0 absent=0 complete=0
for delay in 0 0.3 0.8 1.5 2.5 4 6 9 15; do
  rm -rf spread
  interrupt spread "$delay" TERM
  tally spread "kill after $delay s" whole spread
done
echo "kills through the run: $absent x absent, $complete x whole"
check "kills through the run: the output folder is absent or whole" $bad

# study: killed while it runs detect on the scans of a cohort, the study folder is absent or whole.
mkdir -p cohort
"$cad" phantom --out cohort/s1 --seed 6 --size 200,200,120 --format nrrd > /dev/null &&
  "$cad" phantom --out cohort/s2 --seed 7 --size 200,200,120 --format nrrd > /dev/null
check "cohort phantoms" $?
bad=0 absent=0 complete=0
for delay in 0.2 1 3; do
  rm -rf study
  kill_when ".study.tmp.%p" "$delay" TERM "$cad" study --cohort cohort --out study --quiet
  tally study "study killed after $delay s" study_whole
done
echo "study kills: $absent x absent, $complete x whole"
check "study killed mid-run: the folder is absent or whole" $bad

# phantom writing a DICOM series (into its folder's temporary): killed while the slices are written, no
# half series, no temporary.
mkdir -p dcm
kill_when ".dcm.tmp.%p/.dicom.tmp.%p" 0 INT "$cad" phantom --out dcm --seed 3 --size "$size"
if [ -e dcm/dicom ]; then
  [ "$(ls dcm/dicom | wc -l)" -eq "${size##*,}" ]
else
  [ "$rc" -eq 130 ] && [ -z "$(ls -A dcm)" ]
fi
check "phantom DICOM series interrupted: absent or all ${size##*,} slices (exit $rc)" $?
no_temporaries && (cd dcm && no_temporaries); check "phantom DICOM series interrupted: no temporary folder" $?

# The memory budget.
expect_error "--max-memory below the scan's need" 1 "memory budget" \
  "$cad" detect --image scan/volume.nrrd --out small --max-memory 64M --quiet
[ ! -e small ] && no_temporaries; check "refused by the budget: no output folder" $?
expect_error "--max-memory that is not a size" 2 "max-memory" \
  "$cad" detect --image scan/volume.nrrd --out small --max-memory lots --quiet
expect_error "phantom beyond the budget" 1 "memory budget" \
  "$cad" phantom --out huge --size 4096,4096,4096 --max-memory 1G
[ ! -e huge/volume.nrrd ] && [ ! -e huge/dicom ]; check "no phantom written beyond the budget" $?

cli_finish interrupt.sh

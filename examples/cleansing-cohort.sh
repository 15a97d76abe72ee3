#!/usr/bin/env bash
# The electronic-cleansing cohort: tagged phantoms of the stratum "fluid" (pools 5-25 mm deep at 300-1000 HU, a
# stretch filled in half of them, coated polyps, tagged stool), written as DICOM, each with its dry twin (the same
# scan without its fluid, phantom --dry).  Every tagged scan is analysed with cleansing off and on, every dry twin
# with the default (auto); examples/cleansing_report.py prints the figures.
#
# usage: examples/cleansing-cohort.sh POLYP_CAD WORK [SCANS (10)] [FIRST_SEED (40000)] [JOBS (2)]
# The seeds 40000.. are used by nothing else (training 10000.., test 20000.., the fixed phantom 1-10).
set -euo pipefail
cad=$1
work=$2
scans=${3:-10}
first=${4:-40000}
jobs=${5:-2}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"

one() {
  local seed=$1 dir="$work/s$1"
  mkdir -p "$dir"
  [ -f "$dir/wet/truth.json" ] ||
    "$cad" phantom --randomize --stratum fluid --seed "$seed" --out "$dir/wet" >/dev/null 2>&1
  [ -f "$dir/drysrc/truth.json" ] ||
    "$cad" phantom --randomize --stratum fluid --seed "$seed" --dry --out "$dir/drysrc" >/dev/null 2>&1
  [ -f "$dir/off/marks.json" ] ||
    "$cad" detect --dicom "$dir/wet/dicom" --out "$dir/off" --cleansing off --render none --quiet >/dev/null
  [ -f "$dir/on/marks.json" ] ||
    "$cad" detect --dicom "$dir/wet/dicom" --out "$dir/on" --cleansing on --render none --quiet >/dev/null
  [ -f "$dir/dry/marks.json" ] ||
    "$cad" detect --dicom "$dir/drysrc/dicom" --out "$dir/dry" --render none --quiet >/dev/null
  echo "s$seed done"
}
export -f one
export cad work
seq "$first" $((first + scans - 1)) | xargs -P "$jobs" -I{} bash -c 'one {}'
/usr/bin/env python3 "$here/cleansing_report.py" "$work" --json "$work/report.json"

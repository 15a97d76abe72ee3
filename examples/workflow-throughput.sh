#!/usr/bin/env bash
# Throughput of the Snakemake cohort workflow against the plain shell loop it replaces, in one run on the same
# studies: randomized phantom series (stratum standard) are made first (not timed); then the loop (detect on each
# study, then study on the cohort) and the workflow (detect, QC, study, cohort report) run with the same detect
# options, one after the other, and their wall times and ratio are printed.  The two studies' candidate tables
# must be the same.
# Both give detect 2 threads (the workflow's default detect.threads) and use all cores.
# usage: bash examples/workflow-throughput.sh POLYP_CAD WORKDIR [STUDIES (10)] [MAX_VOXELS (30)]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cad=$(realpath "$1")
work=$2
n=${3:-10}
voxels=${4:-30}
cores=$(nproc)
mkdir -p "$work"
cd "$work"
if [ -e site ] || [ -e loop ] || [ -e workflow ]; then
  echo "workflow-throughput: $work already holds site/, loop/ or workflow/: give an empty folder" >&2
  exit 1
fi

echo "making $n phantom studies ($voxels M voxels each)" >&2
printf 'study_id,dicom,annotations,role\n' > cohort.csv
for k in $(seq 1 "$n"); do
  "$cad" phantom --randomize --stratum standard --seed "$k" --max-voxels "$voxels" --out "site/study-$k" 2> phantom.log
  printf 'study-%d,site/study-%d/dicom,site/study-%d/truth.json,test\n' "$k" "$k" "$k" >> cohort.csv
done

detect_options=(--threads 2 --max-memory 4096M --render none --sr --quiet)

mkdir -p loop/studies
echo "shell loop" >&2
start=$(date +%s.%N)
for k in $(seq 1 "$n"); do
  "$cad" detect --dicom "site/study-$k/dicom" --out "loop/studies/study-$k" "${detect_options[@]}" 2> "loop-$k.log" ||
    echo "study-$k: $(tail -1 "loop-$k.log")" >&2
  mkdir -p "loop/cohort/study-$k"
  ln -s "$PWD/site/study-$k/dicom" "loop/cohort/study-$k/dicom"
  ln -s "$PWD/site/study-$k/truth.json" "loop/cohort/study-$k/truth.json"
  ln -s "$PWD/loop/studies/study-$k" "loop/cohort/study-$k/detect"
done
"$cad" study --cohort loop/cohort --out loop/study --threads 2 --max-memory 4096M --quiet > loop-study.log 2>&1
loop=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')

echo "workflow" >&2
start=$(date +%s.%N)
snakemake --snakefile "$top/workflow/Snakefile" --cores "$cores" --quiet \
  --config cohort=cohort.csv results=workflow polyp_cad="$cad" > workflow.log 2>&1
flow=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')

same=no
cmp -s loop/study/candidates.csv workflow/study/candidates.csv && same=yes
printf 'studies %d (%d M voxels), cores %d: shell loop %.1f s, workflow %.1f s, ratio %.3f; same candidates: %s\n' \
  "$n" "$voxels" "$cores" "$loop" "$flow" "$(awk -v a="$loop" -v b="$flow" 'BEGIN { print b / a }')" "$same"
[ "$same" = yes ]

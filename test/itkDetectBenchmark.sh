#!/usr/bin/env bash
# Benchmark of `polyp-cad detect` on one DICOM series against a reference reader, in one invocation: dcm2niix
# (when installed) converts the series to NIfTI, then `detect` runs under /usr/bin/time -v, RUNS times each, and
# the script prints each stage's time (summary.json "seconds": read, lumen, cleansing, candidates, lines and
# features; the rest of the wall time is start-up, the model, writing the results and the renderings), the peak
# memory, and the ratios: read / dcm2niix and detect / dcm2niix.  Medians over the runs.  It also checks that every
# run, and a run with one thread, gives the same candidates.csv and marks.json.  It measures; it does not assert
# speed (exit status 0 unless a run fails or the results differ).
# usage: itkDetectBenchmark.sh POLYP_CAD WORKDIR [RUNS=3] [SERIES_FOLDER]
#   Without SERIES_FOLDER the 512 x 512 x 300 phantom (seed 1, 0.77 x 0.77 x 1.6 mm) is written to WORKDIR first
#   (not timed).
set -eu
cad=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
work=$2 runs=${3:-3} series=${4:-}
mkdir -p "$work"
work=$(cd "$work" && pwd)
if [ -z "$series" ]; then
  series=$work/scan-1/dicom
  [ -f "$work/scan-1/truth.json" ] || "$cad" phantom --out "$work/scan-1" --seed 1 --size 512,512,300 --format dicom >/dev/null
fi
series=$(cd "$series" && pwd)
echo "series: $series ($(ls "$series" | wc -l) files, $(du -sh "$series" | cut -f1)); machine: $(nproc) cores," \
  "$(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo), load $(cut -d' ' -f1-3 /proc/loadavg)"

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

reference=""
if command -v dcm2niix >/dev/null; then
  rm -rf "$work/nifti" && mkdir -p "$work/nifti"
  for run in $(seq 1 "$runs"); do
    if ! /usr/bin/time -f "%e %M" -o "$work/time.txt" dcm2niix -z n -o "$work/nifti" -f "run$run" "$series" >/dev/null 2>&1 ||
      ! ls "$work/nifti"/run"$run"*.nii >/dev/null 2>&1; then
      echo "dcm2niix cannot convert this series (its transfer syntax?): no reference reader, no ratios"
      rm -f "$work/dcm2niix.txt"
      break
    fi
    read -r wall rss <"$work/time.txt"
    echo "$wall" >>"$work/dcm2niix.txt"
    echo "dcm2niix run $run: $wall s, peak RSS $((rss / 1024)) MB"
  done
  if [ -f "$work/dcm2niix.txt" ]; then
    reference=$(median <"$work/dcm2niix.txt")
    rm -f "$work/dcm2niix.txt"
  fi
else
  echo "dcm2niix is not installed (apt-get install dcm2niix): no reference reader, no ratios"
fi

rm -f "$work/stages.txt"
for run in $(seq 1 "$runs"); do
  rm -rf "$work/detect-$run"
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$cad" detect --dicom "$series" --out "$work/detect-$run" --quiet >/dev/null
  read -r wall rss <"$work/time.txt"
  /usr/bin/env python3 - "$work/detect-$run/summary.json" "$wall" "$rss" "$run" >>"$work/stages.txt" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))["seconds"]
wall, rss = float(sys.argv[2]), int(sys.argv[3]) // 1024
rest = wall - s.get("read", 0.0) - s["total"]
print(sys.argv[4], wall, rss, s.get("read", 0.0), s["lumen"], s["cleansing"], s["candidates"],
      s["streamlines_and_features"], rest)
EOF
done
rm -rf "$work/detect-threads-1"
"$cad" detect --dicom "$series" --out "$work/detect-threads-1" --threads 1 --quiet >/dev/null
same=yes
for folder in "$work"/detect-*; do
  for file in candidates.csv marks.json; do
    # marks.json names its source as given: the same folder in every run here
    cmp -s "$work/detect-1/$file" "$folder/$file" || same=no
  done
done

echo "detect runs (s; peak RSS MB):"
echo "  run   wall   peak   read  lumen  cleansing  candidates  lines+features  rest"
awk '{printf "  %3d  %5.2f  %5d  %5.2f  %5.2f  %9.2f  %10.2f  %14.2f  %4.2f\n", $1, $2, $3, $4, $5, $6, $7, $8, $9}' \
  "$work/stages.txt"
wall=$(cut -d' ' -f2 "$work/stages.txt" | median)
rss=$(cut -d' ' -f3 "$work/stages.txt" | median)
readTime=$(cut -d' ' -f4 "$work/stages.txt" | median)
echo "median: detect $wall s wall, peak $rss MB, read $readTime s"
if [ -n "$reference" ]; then
  awk -v r="$readTime" -v w="$wall" -v d="$reference" \
    'BEGIN {printf "ratios to dcm2niix (%.2f s): read %.2f, detect %.2f\n", d, r / d, w / d}'
fi
echo "candidates.csv and marks.json identical in every run and with --threads 1: $same"
[ "$same" = yes ]

#!/usr/bin/env bash
# The main job on the embedded default: a small cohort of synthetic CT colonography scans written as
# DICOM series, `polyp-cad detect` on each, `polyp-cad study` on all, and the §6.1 table printed.
# usage: examples/demo.sh [SCANS] [OUTDIR]     (default 5 scans into out/demo)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cad="$top/build/bin/polyp-cad"
scans=${1:-5}
out=${2:-$top/out/demo}
[ -x "$cad" ] || { echo "demo: $cad is missing: build first (examples/build.sh)" >&2; exit 1; }
mkdir -p "$out/cohort"
for seed in $(seq 1 "$scans"); do
  scan="$out/cohort/scan$(printf %02d "$seed")"
  if [ ! -f "$scan/truth.json" ]; then
    "$cad" phantom --out "$scan" --seed "$seed" --format dicom
  fi
  "$cad" detect --dicom "$scan/dicom" --out "$scan/detect"
done
"$cad" study --cohort "$out/cohort" --out "$out/study" --quiet
echo "demo: per-scan results in $out/cohort/*/detect, the study in $out/study (study.json, table.txt, froc_*.csv)"

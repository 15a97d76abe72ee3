#!/usr/bin/env bash
# Benchmark of the candidate pre-detection from DICOM to candidate list on a 512 x 512 x 300 scan
# (0.77 x 0.77 x 1.6 mm): `polyp-cad phantom` writes the series (not timed), then
# `polyp-cad candidates --dicom` runs under /usr/bin/time -v, RUNS times.  Reports wall time, CPU use and
# peak resident memory of each run, and the polyps >= 6 mm found.  It measures; it does not assert.
# Bars (issue 4): <= 20 s on 2 cores, peak memory <= 3 GB.
# usage: itkCandidateBenchmark.sh POLYP_CAD WORKDIR [RUNS=3] [SEED=1]
set -eu
cad=$1 work=$2 runs=${3:-3} seed=${4:-1}
mkdir -p "$work" && cd "$work"
if [ ! -f "scan-$seed/truth.json" ]; then
  "$cad" phantom --out "scan-$seed" --seed "$seed" --size 512,512,300 --format dicom
fi
echo "scan: 512 x 512 x 300 voxels, 0.77 x 0.77 x 1.6 mm, seed $seed, $(ls "scan-$seed/dicom" | wc -l) DICOM files;" \
  "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for run in $(seq 1 "$runs"); do
  /usr/bin/time -v "$cad" candidates --dicom "scan-$seed/dicom" --out candidates.csv --force 2> time.txt
  wall=$(grep 'Elapsed (wall clock)' time.txt | awk '{print $NF}')
  rss=$(grep 'Maximum resident set size' time.txt | awk '{print $NF}')
  cpu=$(grep 'Percent of CPU' time.txt | awk '{print $NF}')
  stages=$(grep 'polyp-cad candidates:' time.txt | sed 's/.*(\(.*\))/\1/')
  echo "run $run: wall $wall, CPU $cpu, peak RSS $((rss / 1024)) MB; $stages"
done
python3 - "scan-$seed/truth.json" candidates.csv <<'EOF'
import csv, json, math, sys
truth = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
centres = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in rows]
big = [p for p in truth["polyps"] if p["diameter"] >= 6.0]
found = [p for p in big if any(math.dist(c, p["centre"]) <= p["diameter"] for c in centres)]
true = sum(1 for c in centres if any(math.dist(c, p["centre"]) <= p["diameter"] for p in truth["polyps"]))
print(f"{len(rows)} candidates: polyps >= 6 mm found {len(found)}/{len(big)}, false candidates {len(rows) - true}")
EOF

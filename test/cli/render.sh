#!/usr/bin/env bash
# polyp-cad render on a phantom patch, headless (no DISPLAY: the program starts its own Xvfb): the image's
# size, the share of pixels the wall covers, tube pixels of each family's colour, the selected lines, two
# renders identical, the .vtp outputs, and bad input (one-line message, non-zero exit, no image).
# usage: render.sh POLYP_CAD WORKDIR
set -u
cad=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work"
unset DISPLAY
py=/usr/bin/python3
pass=0 fail=0
check() { if [ "$2" -eq 0 ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi; }
expect_error() { # name, expected exit code, expected message fragment, command...
  local name=$1 code=$2 fragment=$3; shift 3
  "$@" > out.txt 2> err.txt; local rc=$?
  grep -v -e '^polyp-cad: read' -e '^read ' err.txt > err1.txt # reader decisions are not errors
  [ "$rc" -eq "$code" ] && grep -q -- "$fragment" err1.txt && [ "$(wc -l < err1.txt)" -eq 1 ]
  local ok=$?
  [ $ok -eq 0 ] || echo "  exit $rc, stderr: $(cat err.txt)"
  check "$name" $ok
}
measure() { $py "$here/render_image.py" "$1"; }
field() { $py -c "import json,sys; print(json.load(open('$1'))['$2'])"; }

"$cad" phantom --out scan --seed 3 --size 200,200,120 --polyps 3 --format nrrd > /dev/null; check "phantom" $?
# The largest sessile polyp of the phantom (its centre as the patch centre).
centre=$($py -c "
import json; p = json.load(open('scan/truth.json'))['polyps']
s = [q for q in p if q['shape'] == 'sessile'] or p
q = max(s, key=lambda q: q['diameter']); print(','.join('%.3f' % v for v in q['centre']))")

"$cad" render --image scan/volume.nrrd --center "$centre" --size 640x480 --selected --out both.png \
  --surface surface.vtp --lines lines.vtp > run.json 2> run.err
check "render runs without a display" $?
measure both.png > both.json
check "image is 640 x 480" "$([ "$(field both.json width)" = 640 ] && [ "$(field both.json height)" = 480 ]; echo $?)"
covered=$(field both.json covered)
check "the wall covers 20-95 % of the scene ($covered)" "$($py -c "exit(0 if 0.2 <= $covered <= 0.95 else 1)"; echo $?)"
check "tubes of the maximum family (red): $(field both.json red) pixels" "$([ "$(field both.json red)" -gt 300 ]; echo $?)"
check "tubes of the minimum family (blue): $(field both.json blue) pixels" "$([ "$(field both.json blue)" -gt 300 ]; echo $?)"
selected=$(grep -o '"selected": [0-9]*' run.json | cut -d' ' -f2)
check "selected lines highlighted (yellow: $(field both.json yellow) pixels, $selected selected)" \
  "$([ "${selected:-0}" -eq 0 ] || [ "$(field both.json yellow)" -gt 100 ]; echo $?)"

"$cad" render --image scan/volume.nrrd --center "$centre" --size 640x480 --selected --out again.png > /dev/null 2>&1
cmp -s both.png again.png; check "two renders of the same input are identical" $?

"$cad" render --image scan/volume.nrrd --center "$centre" --size 320x240 --family max --out max.png > /dev/null 2>&1
measure max.png > max.json
check "--family max: red tubes, no blue ones ($(field max.json red) / $(field max.json blue))" \
  "$([ "$(field max.json red)" -gt 50 ] && [ "$(field max.json blue)" -lt 10 ] && [ "$(field max.json yellow)" -lt 10 ]; echo $?)"
check "--family max --size 320x240" "$([ "$(field max.json width)" = 320 ] && [ "$(field max.json height)" = 240 ]; echo $?)"
DISPLAY=:77 "$cad" render --image scan/volume.nrrd --center "$centre" --size 320x240 --family max --out max2.png > /dev/null 2>&1
cmp -s max.png max2.png; check "a DISPLAY that does not open falls back to the private Xvfb" $?

grep -q '<VTKFile type="PolyData"' surface.vtp && grep -q 'Name="Normals"' surface.vtp
check "surface.vtp: polydata with normals" $?
grep -q 'NumberOfPolys="[1-9]' surface.vtp; check "surface.vtp has triangles" $?
grep -q 'NumberOfLines="[1-9]' lines.vtp; check "lines.vtp has lines" $?

# detect: one PNG (and surface .vtp) per candidate with --render all, per mark by default, none with none.
"$cad" detect --image scan/volume.nrrd --out det-all --render all --quiet > /dev/null 2>&1; check "detect --render all" $?
# Every candidate with lines of curvature is drawn (one without any has no surface to look at).
rows=$($py -c "
import csv; r = list(csv.DictReader(open('det-all/candidates.csv')))
print(sum(1 for c in r if float(c['streamlines']) + float(c['streamlines_min']) > 0))")
check "one image per candidate with streamlines ($rows)" "$([ "$(ls det-all/candidate-*.png | grep -vc surface)" -eq "$rows" ] && [ "$(ls det-all/candidate-*-surface.vtp | wc -l)" -eq "$rows" ]; echo $?)"
"$cad" detect --image scan/volume.nrrd --out det-marks --quiet > /dev/null 2>&1
marks=$($py -c "import json; print(len(json.load(open('det-marks/marks.json'))['marks']))")
check "one image per CAD mark by default ($marks)" "$([ "$(ls det-marks | grep -c '^candidate-[0-9]*\.png$')" -eq "$marks" ]; echo $?)"
"$cad" detect --image scan/volume.nrrd --out det-marks1 --threads 1 --quiet > /dev/null 2>&1
same=0
for f in det-marks/candidate-*.png; do cmp -s "$f" "det-marks1/$(basename "$f")" || same=1; done
check "mark images identical for 1 thread and all threads" $same
"$cad" detect --image scan/volume.nrrd --out det-none --render none --quiet > /dev/null 2>&1
check "no images with --render none" "$(! ls det-none | grep -q png; echo $?)"
cmp -s det-marks/candidates.csv det-none/candidates.csv; check "rendering does not change the results" $?
first=$(ls det-all | grep -m1 '^candidate-[0-9]*\.png$')
measure "det-all/$first" > cand.json
check "candidate image 640 x 480 with the wall" "$([ "$(field cand.json width)" = 640 ] && $py -c "exit(0 if $(field cand.json covered) > 0.05 else 1)"; echo $?)"

# study: the plots and index.html (relative links to files that exist, nothing external).
mkdir -p cohort && cp -r scan cohort/scan && cp -r det-marks cohort/scan/detect
"$cad" study --cohort cohort --out study --quiet > /dev/null 2>&1; check "study runs" $?
measure study/scatter.png > scatter.json
check "scatter.png 800 x 600" "$([ "$(field scatter.json width)" = 800 ] && [ "$(field scatter.json height)" = 600 ]; echo $?)"
labels=$($py -c "
import csv; r = list(csv.DictReader(open('study/candidates.csv'))); print(sum(c['label'] == '1' for c in r), sum(c['label'] == '0' for c in r))")
set -- $labels
check "scatter: red dots for the $1 true positives, blue crosses for the $2 false ones" \
  "$({ [ "$1" -eq 0 ] || [ "$(field scatter.json red)" -gt 20 ]; } && { [ "$2" -eq 0 ] || [ "$(field scatter.json blue)" -gt 20 ]; }; echo $?)"
check "froc.png and roc-winding_angle.png" "$([ -s study/froc.png ] && [ -s study/roc-winding_angle.png ]; echo $?)"
$py - study/index.html << 'PY'
import os, re, sys
html = open(sys.argv[1]).read()
links = re.findall(r'(?:src|href)="([^"]+)"', html)
base = os.path.dirname(sys.argv[1])
bad = [l for l in links if "://" in l or l.startswith("/") or not os.path.exists(os.path.join(base, l))]
images = [l for l in links if l.startswith("images/") and l.endswith(".png")]
sys.exit(0 if links and not bad and "<script" not in html and len(images) >= 1 else 1)
PY
check "index.html: relative links to existing files, candidate images, no scripts" $?
check "index.html shows the scatter, FROC and the 6.1 table" "$(grep -q 'scatter.png' study/index.html && grep -q 'froc.png' study/index.html && grep -q 'winding angle, true positives' study/index.html; echo $?)"
"$cad" study --cohort cohort --out study-none --render none --quiet > /dev/null 2>&1
check "study --render none: no plots" "$([ -s study-none/study.json ] && [ ! -e study-none/scatter.png ]; echo $?)"

expect_error "bad size" 2 "WxH" "$cad" render --image scan/volume.nrrd --center "$centre" --size 10x10000 --out bad.png
expect_error "not a png name" 2 ".png" "$cad" render --image scan/volume.nrrd --center "$centre" --out bad.jpg
expect_error "centre far outside the volume" 1 "error" "$cad" render --image scan/volume.nrrd --center 900,900,900 --out bad.png
expect_error "missing volume" 1 "error" "$cad" render --image nothere.nrrd --center 0,0,0 --out bad.png
check "no image from failed runs" "$([ ! -e bad.png ] && ! ls -a | grep -q 'bad.png.'; echo $?)"

echo "render cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]

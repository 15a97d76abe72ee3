#!/usr/bin/env bash
# polyp-cad streamlines from the command line: lines of curvature on the analytic torus, the JSON summary,
# the CSV and .vtp outputs, and the bad inputs the issue names (one-line message, non-zero exit, no files).
# usage: streamlines.sh POLYP_CAD MAKE_TEST_VOLUME WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 make=$2 work=$3
cli_start "$3"
count() { # family, field: a number from the JSON summary in out.json
  grep -o "\"$1\":{[^}]*}" out.json | grep -o "\"$2\":[0-9]*" | cut -d: -f2
}

"$make" torus torus.nrrd && "$make" flat flat.nrrd
# Patch about the torus's outer equator; the -500 level set is the true surface.
"$cad" streamlines --image torus.nrrd --center 28,0,0 --sigma 1 --iso -500 --out lines.vtp --csv lines.csv > out.json
check "runs" $?
check "one JSON object" "$([ "$(wc -l < out.json)" -eq 1 ] && grep -q '^{"family":"both".*"seconds":' out.json; echo $?)"
maxLines=$(count max streamlines) minLines=$(count min streamlines)
maxPoints=$(count max points) minPoints=$(count min points)
check "both families traced" "$([ "${maxLines:-0}" -gt 3 ] && [ "${minLines:-0}" -gt 3 ]; echo $?)"
check "csv header" "$(head -1 lines.csv | grep -qx 'line,family,closed,x,y,z,nx,ny,nz,k1,k2'; echo $?)"
check "csv has every point" "$([ "$(($(wc -l < lines.csv) - 1))" -eq $((maxPoints + minPoints)) ]; echo $?)"
# Every CSV point on the torus surface (within 0.05 mm), k1 = 1/8 on the tube.
awk -F, 'NR > 1 { rho = sqrt($4 * $4 + $5 * $5); d = sqrt((rho - 20)^2 + $6^2) - 8; if (d < -0.05 || d > 0.05 || ($10 - 0.125)^2 > 0.01^2) bad++ }
  END { exit bad > 0 }' lines.csv
check "points on the true surface, k1 = 1/8" $?
check "vtp counts" "$(grep -q "NumberOfPoints=\"$((maxPoints + minPoints))\" NumberOfVerts=\"0\" NumberOfLines=\"$((maxLines + minLines))\"" lines.vtp; echo $?)"
check "vtp complete" "$(tail -1 lines.vtp | grep -qx '</VTKFile>'; echo $?)"
"$cad" streamlines --image torus.nrrd --center 28,0,0 --sigma 1 --iso -500 --out lines.vtk > /dev/null
check "legacy vtk" "$(grep -qx "POINTS $((maxPoints + minPoints)) double" lines.vtk && grep -q "^LINES $((maxLines + minLines)) " lines.vtk; echo $?)"
expect_error "unknown output format" 2 ".vtp or .vtk" "$cad" streamlines --image torus.nrrd --center 28,0,0 --out lines.obj

# The tube's cross-section circles (max family) close with RK4 + cubic.
"$cad" streamlines --image torus.nrrd --center 28,0,0 --sigma 1 --iso -500 --family max --integrator rk4 \
  --interpolation cubic > out.json
check "rk4 cubic runs" $?
check "max only" "$(! grep -q '"min"' out.json && [ "$(count max closed)" -ge 1 ]; echo $?)"
"$cad" streamlines --image torus.nrrd --center 28,0,0 --sigma 1 --iso -500 --spacing even:1.5 > out.json
check "even spacing runs" $?

expect_error "centre far from any surface" 1 "no streamlines" "$cad" streamlines --image torus.nrrd --center 0,0,12 \
  --radius 4 --iso -500 --out never.vtp --csv never.csv
check "no output on error" "$([ ! -e never.vtp ] && [ ! -e never.csv ] && ! ls .never* > /dev/null 2>&1; echo $?)"
expect_error "patch outside the image" 1 "outside the image" "$cad" streamlines --image torus.nrrd --center 200,0,0
expect_error "radius <= 0" 2 "radius" "$cad" streamlines --image torus.nrrd --center 28,0,0 --radius 0
expect_error "flat image" 1 "no streamlines" "$cad" streamlines --image flat.nrrd --center 0,0,0
expect_error "bad spacing" 2 "spacing" "$cad" streamlines --image torus.nrrd --center 28,0,0 --spacing even:-1
expect_error "bad family" 2 "max|min|both" "$cad" streamlines --image torus.nrrd --center 28,0,0 --family all
expect_error "no centre" 2 "center" "$cad" streamlines --image torus.nrrd
expect_error "missing file" 1 "no such file" "$cad" streamlines --image nothere.nrrd --center 0,0,0

cli_finish "streamlines cli"

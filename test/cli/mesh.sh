#!/usr/bin/env bash
# The mesh path from the command line (paper 4.1): polyp-cad streamlines --surface mesh on the analytic torus,
# polyp-cad compare (Table 1, both surfaces in one run), and bad inputs (one-line message, non-zero exit, no files).
# usage: mesh.sh POLYP_CAD MAKE_TEST_VOLUME WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 make=$2 work=$3
cli_start "$3"
count() { # family, field: a number from the JSON summary in out.json
  grep -o "\"$1\":{[^}]*}" out.json | grep -o "\"$2\":[0-9]*" | cut -d: -f2
}

"$make" torus torus.nrrd && "$make" flat flat.nrrd
"$cad" streamlines --image torus.nrrd --center 28,0,0 --radius 18 --iso -500 --surface mesh --nvv-radius 5 --csv lines.csv \
  --out lines.vtp > out.json
check "mesh runs" $?
check "json names the surface" "$(grep -q '^{"family":"both","surface":"mesh".*"seconds":' out.json; echo $?)"
maxLines=$(count max streamlines) minLines=$(count min streamlines)
maxPoints=$(count max points) minPoints=$(count min points)
check "both families traced" "$([ "${maxLines:-0}" -gt 3 ] && [ "${minLines:-0}" -gt 3 ]; echo $?)"
# The patch (18 mm) holds a whole cross-section circle (16 mm across) through the centre.
check "cross-section circles close" "$([ "$(count max closed)" -ge 1 ]; echo $?)"
check "csv has every point" "$([ "$(($(wc -l < lines.csv) - 1))" -eq $((maxPoints + minPoints)) ]; echo $?)"
# Mesh points lie on the marching-cubes surface: within 0.05 mm of the true torus; k1 = 1/8 within 0.015.
awk -F, 'NR > 1 { rho = sqrt($4 * $4 + $5 * $5); d = sqrt((rho - 20)^2 + $6^2) - 8; if (d < -0.05 || d > 0.05 || ($10 - 0.125)^2 > 0.015^2) bad++ }
  END { exit bad > 0 }' lines.csv
check "points on the surface, k1 = 1/8" $?
check "vtp counts" "$(grep -q "NumberOfPoints=\"$((maxPoints + minPoints))\" NumberOfVerts=\"0\" NumberOfLines=\"$((maxLines + minLines))\"" lines.vtp; echo $?)"

printf 'x,y,z\n28,0,0\n0,28,0\n-12,0,0\n' > centres.csv
"$cad" compare --image torus.nrrd --centers centres.csv --iso -500 --sigma 1 --radius 10 --out patches.csv > table.txt
check "compare runs" $?
check "table rows" "$(grep -q '^average number of streamlines' table.txt && grep -q '^average number of points' table.txt &&
  grep -q '^average computation time' table.txt && grep -q '43.3 *41.2$' table.txt; echo $?)"
check "per-patch csv" "$([ "$(grep -c ',mesh,' patches.csv)" -eq 3 ] && [ "$(grep -c ',implicit,' patches.csv)" -eq 3 ]; echo $?)"

expect_error "no surface in the patch" 1 "mesh of the patch is empty" "$cad" streamlines --image torus.nrrd \
  --center 0,0,12 --radius 3 --iso -500 --surface mesh --out never.vtp --csv never.csv
check "no output on error" "$([ ! -e never.vtp ] && [ ! -e never.csv ] && ! ls .never* > /dev/null 2>&1; echo $?)"
expect_error "flat image" 1 "no streamlines" "$cad" streamlines --image flat.nrrd --center 0,0,0 --surface mesh
expect_error "bad surface" 2 "implicit|mesh" "$cad" streamlines --image torus.nrrd --center 28,0,0 --surface nurbs
expect_error "rk4 on the mesh" 2 "implicit only" "$cad" streamlines --image torus.nrrd --center 28,0,0 \
  --surface mesh --integrator rk4
expect_error "bad nvv radius" 2 "nvv-radius" "$cad" streamlines --image torus.nrrd --center 28,0,0 --surface mesh \
  --nvv-radius 0
expect_error "compare without centres" 2 "centers" "$cad" compare --image torus.nrrd
printf 'x,y,z\n' > none.csv
expect_error "compare with no centres" 2 "no points" "$cad" compare --image torus.nrrd --centers none.csv
expect_error "compare, missing file" 1 "cannot open" "$cad" compare --image torus.nrrd --centers nothere.csv
expect_error "compare, missing truth" 1 "nothere.json" "$cad" compare --image torus.nrrd --centers centres.csv \
  --truth nothere.json --out never.csv
check "compare leaves no csv on error" "$([ "$(ls | grep -c patches)" -eq 1 ]; echo $?)"

cli_finish "mesh cli"

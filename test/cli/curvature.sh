#!/usr/bin/env bash
# polyp-cad curvature from the command line: the torus's analytic curvature, --project, and every bad input
# the issue names (a clear one-line message and a non-zero exit, no half-written output).
# usage: curvature.sh POLYP_CAD MAKE_TEST_VOLUME WORKDIR
source "$(dirname "$0")/lib.sh"
cad=$1 make=$2 work=$3
cli_start "$3"

"$make" torus torus.nrrd && "$make" flat flat.nrrd && "$make" slice slice.nrrd && "$make" vector vector.nrrd
# Outer equator (28, 0, 0): k1 = 1/8, k2 = 1/28; inner equator (12, 0, 0): k2 = -1/12; a point in the air.
printf 'x,y,z\n28,0,0\n0,-12,0\n20,0,8\n40,40,40\n0,0,0\n' > pts.csv
"$cad" curvature --image torus.nrrd --points pts.csv --sigma 1 --out res.csv; check "runs" $?
check "header" "$(head -1 res.csv | grep -qx 'x,y,z,k1,k2,e1x,e1y,e1z,e2x,e2y,e2z,nx,ny,nz,si,cv,status'; echo $?)"
awk -F, 'NR==2 { exit !(($4 - 0.125)^2 < 0.002^2 && ($5 - 1/28)^2 < 0.002^2 && $17 == "ok" && $12 > 0.99) }' res.csv
check "outer equator k1 = 1/8, k2 = 1/28, normal +x" $?
awk -F, 'NR==3 { exit !(($4 - 0.125)^2 < 0.002^2 && ($5 + 1/12)^2 < 0.003^2 && $13 > 0.99) }' res.csv
check "inner equator k2 = -1/12, normal towards the axis" $?
awk -F, 'NR==5 { exit !($17 == "outside" && $4 == 0) }' res.csv; check "outside point: status, no numbers" $?
awk -F, 'NR==6 { exit !($17 == "flat" || $17 == "ok") }' res.csv; check "centre of the torus answered" $?
! grep -qi nan res.csv; check "no NaN" $?

# --project moves points 0.6 mm off the surface onto it (the -500 level set is the true surface).
printf 'x,y,z\n28.6,0,0\n0,27.4,0\n' > off.csv
"$cad" curvature --image torus.nrrd --points off.csv --sigma 1 --iso -500 --project --interpolation cubic --out proj.csv
check "project runs" $?
awk -F, 'NR==2 { exit !(($1 - 28)^2 < 0.02^2) } NR==3 { exit !(($2 - 28)^2 < 0.02^2) }' proj.csv
check "projected onto the true surface" $?

# Flat region: status flat, no NaN.
"$cad" curvature --image flat.nrrd --points pts.csv --out flat.csv; check "flat runs" $?
awk -F, 'NR==2 { exit !($17 == "flat" && $4 == 0 && $5 == 0) }' flat.csv; check "flat status" $?

expect_error "missing file" 1 "no such file" "$cad" curvature --image nothere.nrrd --points pts.csv
expect_error "2-D image" 1 "2-D image" "$cad" curvature --image slice.nrrd --points pts.csv
expect_error "vector image" 1 "components" "$cad" curvature --image vector.nrrd --points pts.csv
expect_error "sigma <= 0" 2 "sigma" "$cad" curvature --image torus.nrrd --points pts.csv --sigma 0
expect_error "sigma not a number" 2 "expected a number" "$cad" curvature --image torus.nrrd --points pts.csv --sigma abc
printf 'x,y,z\n1,2,3\n1,zz,3\n' > bad.csv
expect_error "bad row" 1 "bad.csv:3" "$cad" curvature --image torus.nrrd --points bad.csv --out never.csv
check "no output on error" "$([ ! -e never.csv ] && ! ls .never.csv.tmp* > /dev/null 2>&1; echo $?)"
printf 'a,b\n1,2\n' > nohead.csv
expect_error "no x,y,z header" 1 "header" "$cad" curvature --image torus.nrrd --points nohead.csv
expect_error "unknown option" 2 "unknown option" "$cad" curvature --image torus.nrrd --points pts.csv --bogus
expect_error "no input" 2 "exactly one of" "$cad" curvature --points pts.csv
expect_error "bad interpolation" 2 "linear|cubic" "$cad" curvature --image torus.nrrd --points pts.csv --interpolation quintic
expect_error "not an image" 1 "not an image" "$cad" curvature --image pts.csv --points pts.csv

cli_finish "curvature cli"

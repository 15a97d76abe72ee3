#!/usr/bin/env bash
# Installs the module from build/ into a scratch prefix and builds two downstream projects with
# find_package: test/consumer (the whole package) and test/consumer-core (the curvature library alone,
# which must link neither GDCM, DCMTK nor the CAD library).
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$top/build" --prefix "$work/prefix" > "$work/install.log"
passed=0
for project in consumer consumer-core; do
  cmake -S "$top/test/$project" -B "$work/$project" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
    > "$work/$project-configure.log"
  cmake --build "$work/$project" > "$work/$project-build.log"
  "$work/$project/$project"
  passed=$((passed + 1))
done
# The curvature library's consumer: nothing of DICOM or the CAD on its link line or among its libraries.
link="$work/consumer-core/CMakeFiles/consumer-core.dir/link.txt"
if grep -Eio 'gdcm[A-Za-z]*|dcmtk|libdcm[a-z]*|ITKIOGDCM|LinesOfCurvatureCAD' "$link"; then
  echo "consumer-core: links DICOM or CAD libraries ($link)" >&2
  exit 1
fi
if ldd "$work/consumer-core/consumer-core" | grep -Ei 'gdcm|libdcm|ofstd|LinesOfCurvatureCAD'; then
  echo "consumer-core: loads DICOM or CAD libraries" >&2
  exit 1
fi
echo "consumer-core: no GDCM, DCMTK or CAD library linked"
echo "consumer: $passed passed, 0 failed"

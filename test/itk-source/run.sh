#!/usr/bin/env bash
# The module inside a real ITK built from source (ITK 5.4): the remote-module build and the build against that ITK
# build tree through ITKModuleExternal, each with its tests run by ctest; the wrapped stage with Python is the
# third (README, "Inside ITK built from source").  Everything is built outside the repository, with Ninja and
# ccache; the wall time and the disk used of each stage are printed and appended to WORKDIR/times.txt.
# usage: bash test/itk-source/run.sh ITK_SOURCE_TARBALL [WORKDIR (/tmp/loc-itk-source)] [STAGES (remote external)]
#   ITK_SOURCE_TARBALL: InsightToolkit-5.4.x.tar.xz (or .tar.gz) as released by ITK
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
tarball=$(realpath "${1:?usage: run.sh ITK_SOURCE_TARBALL [WORKDIR] [STAGES]}")
work=${2:-/tmp/loc-itk-source}
stages=${3:-remote external}
jobs=$(nproc)
mkdir -p "$work"
work=$(realpath "$work")
case "$work/" in "$top"/*) echo "run.sh: WORKDIR must lie outside the repository" >&2; exit 1 ;; esac

launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

stamp() { date +%s; }
report() { # stage, start, folders...
  local stage=$1 seconds=$(($(stamp) - $2)) disk
  shift 2
  disk=$(du -scm "$@" | tail -1 | cut -f1)
  echo "stage $stage: ${seconds} s, ${disk} MB in $*" | tee -a "$work/times.txt"
}

# The ITK source: unpacked once; the module appears in Modules/Remote as a link to this repository.
src=$work/itk-src
if [ ! -f "$src/CMakeLists.txt" ]; then
  echo "unpacking $tarball" >&2
  rm -rf "$src.partial" && mkdir -p "$src.partial"
  tar -xf "$tarball" -C "$src.partial" --strip-components=1
  mv "$src.partial" "$src"
fi
ln -sfn "$top" "$src/Modules/Remote/LinesOfCurvature"

# Only the modules this one needs (itk-module.cmake: DEPENDS, PRIVATE_DEPENDS, COMPILE_DEPENDS, TEST_DEPENDS come
# with Module_LinesOfCurvature), GDCM, DCMTK, zlib and GoogleTest from the system as in the Debian build.
common=(-G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
  -DITK_BUILD_DEFAULT_MODULES=OFF -DITKGroup_Core=OFF -DBUILD_EXAMPLES=OFF -DBUILD_SHARED_LIBS=ON
  -DITK_USE_SYSTEM_GDCM=ON -DITK_USE_SYSTEM_DCMTK=ON -DITK_USE_SYSTEM_ZLIB=ON -DITK_USE_SYSTEM_GOOGLETEST=ON
  -DITK_WRAP_PYTHON=OFF -DITK_USE_KWSTYLE=OFF -DITK_FORBID_DOWNLOADS=ON -Wno-dev)

for stage in $stages; do
  case $stage in
    remote)
      # 1. Inside the ITK tree: Module_LinesOfCurvature=ON builds the module and its tests with ITK.
      build=$work/itk-remote
      start=$(stamp)
      cmake -S "$src" -B "$build" "${common[@]}" -DBUILD_TESTING=ON -DModule_LinesOfCurvature=ON \
        > "$work/remote-configure.log" 2>&1 || { tail -30 "$work/remote-configure.log" >&2; exit 1; }
      cmake --build "$build" --parallel "$jobs" > "$work/remote-build.log" 2>&1 ||
        { grep -m 20 -B 2 -A 8 "error" "$work/remote-build.log" >&2; exit 1; }
      # The module's own tests: its folder of the ITK build (its GoogleTest cases carry no module label).
      ctest --test-dir "$build/Modules/Remote/LinesOfCurvature/test" -j "$jobs" --output-on-failure --timeout 600 \
        > "$work/remote-test.log" 2>&1 ||
        { tail -40 "$work/remote-test.log" >&2; exit 1; }
      tail -3 "$work/remote-test.log"
      report remote "$start" "$build"
      ;;
    external)
      # 2. Against an ITK build tree (the modules above, without this one) through ITKModuleExternal.
      itk=$work/itk-external-itk
      build=$work/itk-external-module
      start=$(stamp)
      cmake -S "$src" -B "$itk" "${common[@]}" -DBUILD_TESTING=OFF -DModule_LinesOfCurvature=OFF \
        -DModule_ITKImageFeature=ON -DModule_ITKImageGradient=ON -DModule_ITKSmoothing=ON -DModule_ITKMesh=ON \
        -DModule_ITKIOGDCM=ON -DModule_ITKDCMTK=ON -DModule_ITKImageIntensity=ON -DModule_ITKThresholding=ON \
        -DModule_ITKLabelMap=ON -DModule_ITKConnectedComponents=ON -DModule_ITKBinaryMathematicalMorphology=ON \
        -DModule_ITKDistanceMap=ON -DModule_ITKImageGrid=ON -DModule_ITKImageSources=ON -DModule_ITKGoogleTest=ON \
        -DModule_ITKIONRRD=ON -DModule_ITKIOMeta=ON -DModule_ITKIONIFTI=ON \
        > "$work/external-itk-configure.log" 2>&1 || { tail -30 "$work/external-itk-configure.log" >&2; exit 1; }
      cmake --build "$itk" --parallel "$jobs" > "$work/external-itk-build.log" 2>&1 ||
        { grep -m 20 -B 2 -A 8 "error" "$work/external-itk-build.log" >&2; exit 1; }
      cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" -DITK_DIR="$itk" \
        -DBUILD_TESTING=ON -DITK_USE_KWSTYLE=OFF -DITK_FORBID_DOWNLOADS=ON -Wno-dev > "$work/external-configure.log" 2>&1 || { tail -30 "$work/external-configure.log" >&2; exit 1; }
      cmake --build "$build" --parallel "$jobs" > "$work/external-build.log" 2>&1 ||
        { grep -m 20 -B 2 -A 8 "error" "$work/external-build.log" >&2; exit 1; }
      (cd "$build" && ctest -j "$jobs" --output-on-failure --timeout 600) > "$work/external-test.log" 2>&1 ||
        { tail -40 "$work/external-test.log" >&2; exit 1; }
      tail -3 "$work/external-test.log"
      report external "$start" "$itk" "$build"
      ;;
    *)
      echo "run.sh: unknown stage '$stage' (remote, external)" >&2
      exit 2
      ;;
  esac
done

#!/usr/bin/env bash
# The whole C++ test suite (every GoogleTest driver and the command-line tests) built with clang 14 and
# AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/, then run.  Any sanitizer report
# fails the run (ASan aborts; UBSan is built with -fno-sanitize-recover).  Under the sanitizer the
# tests see LOC_SANITIZER=1 and trim their sizes (never their coverage).
#   bash test/sanitizers/run.sh [BUILD_DIR]      (default: build-asan beside the sources)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build-asan}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
flags="$flags -fsanitize-ignorelist=$top/test/sanitizers/ignorelist.txt"
# Debian's ITK headers know GCC only: see test/clang/itkClangCompilerDetection.h.
cxxflags="$flags -include $top/test/clang/itkClangCompilerDetection.h"
if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1: sanitizer builds are about compile time and checking, not speed; asserts stay on.
  CC=clang-14 CXX=clang++-14 cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DBUILD_TESTING=ON -DLinesOfCurvature_BUILD_PYTHON=OFF \
    -DCMAKE_C_FLAGS_RELEASE="-O1 -g1" -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$cxxflags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" >/dev/null
fi
export LOC_SANITIZER=1
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
start=$(date +%s)
# Everything the tests run; not the benchmark and evaluation programs (run by hand, they assert nothing).
mapfile -t targets < <(ninja -C "$build" -t targets all | sed -n 's/^\(bin\/[^:]*\): .*/\1/p' |
  grep -v -E 'Benchmark|Evaluation|Comparison')
ninja -C "$build" -j "$(nproc)" "${targets[@]}"
built=$(date +%s)
# Everything with LeakSanitizer except the command-line tests that render (render, detect and its
# interrupt test: detect renders its marks by default): with rendering a few 56-byte blocks are left at
# exit, allocated from a module no longer loaded by then (most likely Mesa's GL driver), which LeakSanitizer
# cannot name nor a suppression match; polyp-cad with --render none is leak-free.
# ASan and UBSan stay on there.
rendering='^polypCad(Render|Detect|Interrupt)Cli$'
# Not the cohort workflow's test: it checks Snakemake's orchestration (which jobs run, the cohort report), and the
# polyp-cad commands it runs (phantom, detect --render none, study) are the ones the other command-line tests run
# here already.
skipped='^polypCadWorkflowCli$'
(cd "$build" && ctest --output-on-failure --timeout 900 -j "$(nproc)" -E "$rendering|$skipped")
(cd "$build" && ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --output-on-failure --timeout 900 -j "$(nproc)" -R "$rendering")
done_at=$(date +%s)
echo "sanitizers: build $((built - start)) s, tests $((done_at - built)) s"

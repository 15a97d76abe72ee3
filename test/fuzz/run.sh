#!/usr/bin/env bash
# Fuzzing with libFuzzer (clang 14): builds the harnesses into build-fuzz/ (the library instrumented with
# -fsanitize=fuzzer-no-link,address,undefined), writes the seed corpora with the project's own writers
# (locFuzzSeeds), and runs every harness for a bounded time.  A crash, a leak, an undefined behaviour, a
# timeout (10 s per input) or running out of memory (2 GB) fails the run; the input that did it is left
# in build-fuzz/fuzz-artifacts/<harness>/ (commit it under test/fuzz/regressions/<harness>/ with the fix).
#   bash test/fuzz/run.sh [BUILD_DIR]      LOC_FUZZ_SECONDS=N per harness (default 30),
#   LOC_FUZZ_HARNESSES="DicomFile ..." to run some of them, LOC_FUZZ_SEED=N (default 1; 0 = random)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$top/build-fuzz}
seconds=${LOC_FUZZ_SECONDS:-30}
seed=${LOC_FUZZ_SEED:-1}
read -r -a harnesses <<< "${LOC_FUZZ_HARNESSES:-DicomFile PointsCsv TruthJson ModelJson CommandLine}"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
flags="$flags -fsanitize-ignorelist=$top/test/sanitizers/ignorelist.txt"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DBUILD_TESTING=ON -DLinesOfCurvature_BUILD_FUZZERS=ON -DLinesOfCurvature_BUILD_PYTHON=OFF \
    -DCMAKE_C_FLAGS_RELEASE="-O1 -g1" -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags -include $top/test/clang/itkClangCompilerDetection.h" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
fi
targets=(locFuzzSeeds)
for h in "${harnesses[@]}"; do targets+=("locFuzz$h"); done
start=$(date +%s)
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]}"
echo "fuzz: build $(($(date +%s) - start)) s"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
seeds=$build/fuzz-seeds
rm -rf "$seeds"
"$build/bin/locFuzzSeeds" "$seeds"
status=0
printf '%-12s %8s %10s %8s %8s  %s\n' harness seconds execs exec/s cov result
for h in "${harnesses[@]}"; do
  corpus=$build/fuzz-corpus/$h
  artifacts=$build/fuzz-artifacts/$h
  mkdir -p "$corpus" "$artifacts"
  log=$build/fuzz-$h.log
  result=ok
  # The corpus folder keeps what earlier runs found; the seeds are read, never written.
  if ! (cd "$artifacts" && "$build/bin/locFuzz$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=2048 -max_len=65536 -print_final_stats=1 -seed="$seed" -artifact_prefix="$artifacts/" \
      "$corpus" "$seeds/$h") >"$log" 2>&1; then
    result="FAILED (see $log; input in $artifacts/)"
    status=1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  printf '%-12s %8s %10s %8s %8s  %s\n' "$h" "$seconds" "${execs:-?}" "${rate:-?}" "${cov:-?}" "$result"
done
exit $status

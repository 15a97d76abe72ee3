#!/usr/bin/env bash
# The whole test command: installs what is missing, builds in Release, runs every test (ctest), then
# builds and runs a downstream consumer against the installed package.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash examples/install-dependencies.sh
bash examples/build.sh
(cd build && ctest --output-on-failure --timeout 600 -j "$(nproc)")
bash test/sanitizers/run.sh && bash test/fuzz/run.sh # ASan+UBSan suite (build-asan/), libFuzzer (build-fuzz/)
bash test/consumer/run.sh

#!/usr/bin/env bash
# The whole test command: installs what is missing, builds in Release, runs every test (ctest), then
# builds and runs a downstream consumer against the installed package.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash examples/install-dependencies.sh
bash examples/build.sh
(cd build && ctest --output-on-failure --timeout 600 -j "$(nproc)")
# Each stage on its own line: under set -e a failure in the first command of an && list would not stop the script.
bash test/sanitizers/run.sh # ASan+UBSan suite (build-asan/)
bash test/fuzz/run.sh       # libFuzzer (build-fuzz/)
bash test/consumer/run.sh

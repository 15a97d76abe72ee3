#!/usr/bin/env bash
# Configures and builds LinesOfCurvature in Release into build/ (ccache when present).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON
fi
cmake --build build --parallel "$(nproc)"

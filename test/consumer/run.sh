#!/usr/bin/env bash
# Installs the module from build/ into a scratch prefix and builds a consumer with find_package.
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$top/build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$top/test/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer"
echo "consumer: 1 passed, 0 failed"

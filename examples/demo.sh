#!/usr/bin/env bash
# The main job on the embedded default. (Grows with the project: see README.)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/build/bin/polyp-cad" --help

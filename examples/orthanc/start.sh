#!/usr/bin/env bash
# Starts Orthanc as a small PACS that runs polyp-cad on every CT colonography study it receives and stores the
# structured reports back into the study (polyp-cad.lua).  One command:
#   bash examples/orthanc/start.sh [STATE_DIR]        (default: ./polyp-cad-orthanc)
# Orthanc keeps its database and files in STATE_DIR/storage and runs in the foreground (Ctrl-C stops it).
# Settings from the environment:
#   POLYP_CAD           the polyp-cad program (default: build/bin/polyp-cad of this checkout, else polyp-cad on PATH)
#   ORTHANC_HTTP_PORT   REST API and Orthanc Explorer (default 8042; local connections only)
#   ORTHANC_DICOM_PORT  DICOM port (default 4242); ORTHANC_AET its AE title (default POLYPCAD)
#   ORTHANC_STABLE_AGE  seconds without a new instance before a study counts as complete (default 30)
#   POLYP_CAD_OPTIONS   further detect options (e.g. "--operating-point fp=2")
# Orthanc 1.10 listens on every interface: HTTP answers local clients only (RemoteAccessAllowed false), the DICOM
# port accepts stores from any modality.  Run it inside a network namespace (unshare -n) to keep it to 127.0.0.1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
state=${1:-$PWD/polyp-cad-orthanc}
cad=${POLYP_CAD:-}
if [ -z "$cad" ]; then
  if [ -x "$here/../../build/bin/polyp-cad" ]; then
    cad=$(cd "$here/../../build/bin" && pwd)/polyp-cad
  else
    cad=$(command -v polyp-cad || true)
  fi
fi
orthanc=$(command -v Orthanc || true)
[ -n "$orthanc" ] || { echo "start.sh: Orthanc is not installed (Debian package orthanc)" >&2; exit 1; }
[ -n "$cad" ] && [ -x "$cad" ] || { echo "start.sh: polyp-cad not found (build it, or set POLYP_CAD)" >&2; exit 1; }
for value in "${ORTHANC_HTTP_PORT:-8042}" "${ORTHANC_DICOM_PORT:-4242}" "${ORTHANC_STABLE_AGE:-30}"; do
  [[ "$value" =~ ^[0-9]+$ ]] || { echo "start.sh: '$value' is not a whole number" >&2; exit 2; }
done
mkdir -p "$state/storage" "$state/config" "$state/work"
state=$(cd "$state" && pwd)
cp "$here/orthanc.json" "$state/config/orthanc.json"
# The settings of this instance; Orthanc merges every .json file of the folder.
python3 - "$state" "$here/polyp-cad.lua" "$cad" <<'PY'
import json, os, sys
state, lua, cad = sys.argv[1:4]
local = {
    "StorageDirectory": os.path.join(state, "storage"),
    "IndexDirectory": os.path.join(state, "storage"),
    "HttpPort": int(os.environ.get("ORTHANC_HTTP_PORT", "8042")),
    "DicomPort": int(os.environ.get("ORTHANC_DICOM_PORT", "4242")),
    "DicomAet": os.environ.get("ORTHANC_AET", "POLYPCAD"),
    "StableAge": int(os.environ.get("ORTHANC_STABLE_AGE", "30")),
    "LuaScripts": [lua],
    "PolypCad": {"Program": cad, "WorkFolder": os.path.join(state, "work"),
                 "Options": os.environ.get("POLYP_CAD_OPTIONS", "")},
}
with open(os.path.join(state, "config", "local.json"), "w") as f:
    json.dump(local, f, indent=2)
PY
exec "$orthanc" "$state/config"

#!/usr/bin/env bash
# The PACS loop with a real Orthanc (examples/orthanc/): Orthanc started by start.sh on free ports with a temporary
# storage folder; an oblique, feet-first phantom series sent with DCMTK's storescu; within 90 s the study holds
# polyp-cad's two reports, whose findings (read with sr-read and with pydicom) match the marks.json of the same
# detect run here (point 0.01 mm, score 0.1 %) and the phantom's polyps; the study is not processed again once it
# carries them; a series without a frame of reference and a study that is not CT get one line in Orthanc's log and
# no report; with Orthanc stopped, the client's commands fail with one line.  Orthanc is stopped and its folder
# removed however the test ends.
# usage: orthanc.sh POLYP_CAD MAKE_OBLIQUE_SERIES WORKDIR
#
# Orthanc 1.10 listens on every interface: where the test may (root, or user namespaces), it runs in a network
# namespace of its own (unshare -n), in which only the loopback exists, so nothing but 127.0.0.1 can reach it.
if [ -z "${LOC_ORTHANC_NETNS:-}" ] && unshare -n true 2> /dev/null; then
  LOC_ORTHANC_NETNS=1 exec unshare -n bash "$0" "$@"
fi
source "$(dirname "$0")/lib.sh"
cad=$1 oblique=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
py=/usr/bin/python3
pacs="$top/examples/orthanc/pacs.py"
began=$(date +%s)
if [ -n "${LOC_ORTHANC_NETNS:-}" ]; then
  ip link set lo up || exit 1
  echo "orthanc: in a private network namespace (loopback only)"
fi
cli_start "$work"
pid=""
stop_orthanc() {
  if [ -n "$pid" ]; then
    kill "$pid" 2> /dev/null
    wait "$pid" 2> /dev/null
    pid=""
  fi
}
finish() {
  local rc=$?
  stop_orthanc
  rm -rf "$work/state"
  exit $rc
}
trap finish EXIT
trap 'exit 1' INT TERM

free_port() { $py -c "import socket; s=socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])"; }
http_port=$(free_port)
dicom_port=$(free_port)
while [ "$dicom_port" = "$http_port" ]; do dicom_port=$(free_port); done
http="http://127.0.0.1:$http_port"
client=("$py" "$pacs" --http "$http" --dicom "127.0.0.1:$dicom_port" --aet POLYPCAD)
study_of() { $py -c "import pydicom,glob,sys; print(pydicom.dcmread(sorted(glob.glob(sys.argv[1] + '/*'))[0]).StudyInstanceUID)" "$1"; }
wait_log() { # fragment, seconds
  local n
  for n in $(seq 1 $((2 * $2))); do
    grep -q -- "$1" orthanc.log && return 0
    sleep 0.5
  done
  return 1
}

# The series: the one to detect on, one without frame of reference, one that is not CT (both new studies).
"$oblique" 1 feet-first 3 scan 2> oblique.log; check "oblique feet-first series" $?
mkdir nofor mr && cp scan/dicom/* nofor/ && cp scan/dicom/* mr/
uid() { $py -c "import uuid; print('2.25.%d' % uuid.uuid4().int)"; }
dcmodify -q -nb -gin -m "(0020,000d)=$(uid)" -m "(0020,000e)=$(uid)" -ea "(0020,0052)" nofor/* 2> /dev/null
dcmodify -q -nb -gin -m "(0020,000d)=$(uid)" -m "(0020,000e)=$(uid)" -m "(0008,0060)=MR" mr/* 2> /dev/null
study=$(study_of scan/dicom) nofor_study=$(study_of nofor) mr_study=$(study_of mr)
[ -n "$study" ] && [ "$study" != "$nofor_study" ] && [ "$study" != "$mr_study" ]; check "three studies" $?

# Orthanc, started as a user would (start.sh), on free ports.
ORTHANC_HTTP_PORT=$http_port ORTHANC_DICOM_PORT=$dicom_port ORTHANC_STABLE_AGE=2 POLYP_CAD=$cad \
  bash "$top/examples/orthanc/start.sh" "$work/state" > orthanc.log 2>&1 &
pid=$!
up=1
for n in $(seq 1 40); do
  "${client[@]}" status > status.json 2> /dev/null && { up=0; break; }
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.5
done
check "Orthanc answers on 127.0.0.1:$http_port" $up
[ $up -eq 0 ] || { tail -5 orthanc.log; cli_finish "orthanc"; }

sent=$(date +%s)
"${client[@]}" send scan/dicom > /dev/null; check "storescu sends the series" $?
"${client[@]}" send nofor > /dev/null && "${client[@]}" send mr > /dev/null; check "storescu sends the bad series" $?
"${client[@]}" wait "$study" --timeout 90 > stored.json; check "the reports are stored into the study within 90 s" $?
echo "orthanc: reports stored $(($(date +%s) - sent)) s after sending"
"${client[@]}" reports "$study" fetched > /dev/null; check "the reports are fetched back" $?

# The same detect here: its marks.json is what the reports must carry.
"$cad" detect --dicom scan/dicom --out det --quiet --render none > /dev/null; check "detect on the same series" $?
for r in colon-cad-sr measurement-report; do
  "$cad" sr-read fetched/$r.dcm > $r.json; check "sr-read $r from Orthanc" $?
done
$py "$here/sr_check.py" det/marks.json colon-cad-sr.json measurement-report.json; check "sr-read: every mark back" $?
$py "$here/sr_check.py" --pydicom det/marks.json fetched/colon-cad-sr.dcm fetched/measurement-report.dcm
check "pydicom: every mark back" $?
$py - det/marks.json scan/truth.json <<'PY'; check "the marks meet the phantom's polyps" $?
import json, math, sys
marks = json.load(open(sys.argv[1]))["marks"]
polyps = json.load(open(sys.argv[2]))["polyps"]
found = [p for p in polyps if any(math.dist(m["position"], p["centre"]) <= max(p["diameter"], 5.0) for m in marks)]
print("polyps met by a mark: %d of %d" % (len(found), len(polyps)))
sys.exit(0 if found else 1)
PY

# Once it carries its reports the study is not processed again (the reports made it change, so it became stable
# once more), and it holds exactly two reports.
wait_log "study $study: already carries its reports" 30; check "not processed again" $?
$py - "$http" "$study" <<'PY'; check "the study holds the CT series and two SR instances" $?
import json, sys, urllib.request
base, uid = sys.argv[1:3]
get = lambda p, d=None: json.loads(urllib.request.urlopen(urllib.request.Request(base + p, data=d)).read())
study = [f["ID"] for f in get("/tools/lookup", uid.encode()) if f["Type"] == "Study"][0]
series = get("/studies/%s/series" % study)
modalities = sorted(s["MainDicomTags"]["Modality"] for s in series)
sr = sum(len(s["Instances"]) for s in series if s["MainDicomTags"]["Modality"] == "SR")
print("series:", modalities, "SR instances:", sr)
sys.exit(0 if modalities == ["CT", "SR", "SR"] and sr == 2 else 1)
PY

# Bad studies: one line each in Orthanc's log, nothing stored.
wait_log "study $nofor_study: detect failed: .*Frame of Reference.*; nothing stored" 30
check "no frame of reference: one line, nothing stored" $?
wait_log "study $mr_study: no CT series (MR); nothing stored" 30; check "not CT: one line, nothing stored" $?
[ "$(grep -c "polyp-cad: study $nofor_study" orthanc.log)" -ge 1 ] && \
  ! grep "polyp-cad: study $nofor_study" orthanc.log | grep -q "stored 2"; check "nothing stored for them" $?
expect_error "no reports in the study without frame of reference" 1 "holds 0 of polyp-cad's 2 reports" \
  "${client[@]}" reports "$nofor_study" none1
expect_error "no reports in the study that is not CT" 1 "holds 0 of polyp-cad's 2 reports" \
  "${client[@]}" reports "$mr_study" none2
check "no report folder for them" "$([ ! -e none1 ] && [ ! -e none2 ]; echo $?)"
[ "$(ls state/work | wc -l)" -eq 0 ]; check "no temporary folder left in Orthanc's work folder" $?

# Orthanc down: the client's commands fail with one line.
stop_orthanc
expect_error "status with Orthanc down" 1 "cannot reach Orthanc" "${client[@]}" status
expect_error "send with Orthanc down" 1 "is Orthanc running" "${client[@]}" send scan/dicom
expect_error "wait with Orthanc down" 1 "cannot reach Orthanc" "${client[@]}" wait "$study" --timeout 2
expect_error "reports with Orthanc down" 1 "cannot reach Orthanc" "${client[@]}" reports "$study" none3
check "no report folder when Orthanc is down" "$([ ! -e none3 ]; echo $?)"
took=$(($(date +%s) - began))
echo "orthanc: the loop test took $took s"
# Its own bar: two minutes (not under the sanitizers, whose polyp-cad is several times slower).
[ "${LOC_SANITIZER:-0}" = 1 ] || [ "$took" -le 120 ]; check "the loop test within 2 minutes" $?
cli_finish "orthanc"

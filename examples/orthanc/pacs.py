#!/usr/bin/env python3
"""Talks to the polyp-cad Orthanc (start.sh) from outside: send a series, wait for its reports, fetch them.

  pacs.py [--http URL] status
  pacs.py [--http URL] [--dicom HOST:PORT] [--aet AET] send DIR
  pacs.py [--http URL] wait STUDY_UID [--timeout SECONDS]
  pacs.py [--http URL] reports STUDY_UID OUTDIR

status prints Orthanc's name and version; send stores every DICOM file under DIR with DCMTK's storescu (C-STORE to AET at HOST:PORT); wait polls the REST API
until the study holds polyp-cad's two reports (Colon CAD SR and TID 1500 measurement report) and prints their SOP
Instance UIDs as JSON; reports writes them into OUTDIR as colon-cad-sr.dcm and measurement-report.dcm.  Every
failure (Orthanc not running, study unknown, timeout) is one line on standard error and exit status 1; OUTDIR is
written only when both reports were fetched.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

COLON_CAD_SR = "1.2.840.10008.5.1.4.1.1.88.69"
COMPREHENSIVE_3D_SR = "1.2.840.10008.5.1.4.1.1.88.34"
FILES = {COLON_CAD_SR: "colon-cad-sr.dcm", COMPREHENSIVE_3D_SR: "measurement-report.dcm"}


class Failure(Exception):
    pass


def request(base, path, body=None):
    url = base.rstrip("/") + path
    try:
        with urllib.request.urlopen(urllib.request.Request(url, data=body), timeout=30) as answer:
            return answer.read()
    except urllib.error.HTTPError as e:
        raise Failure("Orthanc at %s answered %d to %s" % (base, e.code, path))
    except (urllib.error.URLError, OSError) as e:
        reason = getattr(e, "reason", e)
        raise Failure("cannot reach Orthanc at %s (%s); is it running?" % (base, reason))


def find_reports(base, study_uid):
    """The SOP Instance UID and Orthanc id of each polyp-cad report in the study, by SOP class."""
    found = json.loads(request(base, "/tools/lookup", study_uid.encode()))
    studies = [f["ID"] for f in found if f.get("Type") == "Study"]
    if not studies:
        return None
    reports = {}
    for series in json.loads(request(base, "/studies/%s/series" % studies[0])):
        tags = series.get("MainDicomTags", {})
        if tags.get("Modality") != "SR":
            continue
        if tags.get("Manufacturer") != "LinesOfCurvature" and not tags.get("SeriesDescription", "").startswith("polyp-cad"):
            continue
        for instance in series.get("Instances", []):
            simple = json.loads(request(base, "/instances/%s/simplified-tags" % instance))
            sop_class = simple.get("SOPClassUID", "")
            if sop_class in FILES:
                reports[sop_class] = {"id": instance, "sop_instance_uid": simple.get("SOPInstanceUID", "")}
    return reports


def status(args):
    system = json.loads(request(args.http, "/system"))
    print(json.dumps({"name": system.get("Name"), "version": system.get("Version"), "http": args.http}))


def send(args):
    if not os.path.isdir(args.dir):
        raise Failure("%s: no such folder" % args.dir)
    host, _, port = args.dicom.rpartition(":")
    storescu = shutil.which("storescu")
    if storescu is None:
        raise Failure("storescu not found (Debian package dcmtk)")
    run = subprocess.run([storescu, "-aet", "POLYPCADSCU", "-aec", args.aet, "+sd", "+r", "-to", "20", "-ta", "20",
                          host, port, args.dir], capture_output=True, text=True)
    if run.returncode != 0:
        lines = [l for l in (run.stderr + run.stdout).splitlines() if l.strip()]
        raise Failure("cannot store %s at %s@%s (is Orthanc running?): %s" % (args.dir, args.aet, args.dicom,
                                                                                lines[0] if lines else "storescu failed"))
    print(json.dumps({"sent": args.dir, "to": "%s@%s" % (args.aet, args.dicom)}))


def wait(args):
    deadline = time.monotonic() + args.timeout
    while True:
        reports = find_reports(args.http, args.study)
        if reports is not None and len(reports) == len(FILES):
            print(json.dumps({FILES[k]: v["sop_instance_uid"] for k, v in sorted(reports.items())}))
            return
        if time.monotonic() > deadline:
            state = "unknown to Orthanc" if reports is None else "holds %d of the %d reports" % (len(reports), len(FILES))
            raise Failure("study %s %s after %g s" % (args.study, state, args.timeout))
        time.sleep(1.0)


def fetch(args):
    reports = find_reports(args.http, args.study)
    if reports is None:
        raise Failure("study %s is unknown to Orthanc at %s" % (args.study, args.http))
    if len(reports) != len(FILES):
        raise Failure("study %s holds %d of polyp-cad's %d reports" % (args.study, len(reports), len(FILES)))
    if os.path.exists(args.out):
        raise Failure("%s: exists; not replaced" % args.out)
    parent = os.path.dirname(os.path.abspath(args.out))
    temporary = tempfile.mkdtemp(prefix=".%s.tmp." % os.path.basename(args.out), dir=parent)
    try:
        for sop_class, report in reports.items():
            with open(os.path.join(temporary, FILES[sop_class]), "wb") as f:
                f.write(request(args.http, "/instances/%s/file" % report["id"]))
        os.rename(temporary, args.out)
    finally:
        shutil.rmtree(temporary, ignore_errors=True)
    print(json.dumps({"out": args.out, "files": sorted(FILES.values())}))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--http", default="http://127.0.0.1:8042", help="Orthanc's REST API")
    parser.add_argument("--dicom", default="127.0.0.1:4242", help="Orthanc's DICOM port as HOST:PORT")
    parser.add_argument("--aet", default="POLYPCAD", help="Orthanc's AE title")
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("status")
    p = commands.add_parser("send")
    p.add_argument("dir")
    p = commands.add_parser("wait")
    p.add_argument("study")
    p.add_argument("--timeout", type=float, default=90.0)
    p = commands.add_parser("reports")
    p.add_argument("study")
    p.add_argument("out")
    args = parser.parse_args()
    try:
        {"status": status, "send": send, "wait": wait, "reports": fetch}[args.command](args)
    except Failure as e:
        print("pacs.py %s: %s" % (args.command, e), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

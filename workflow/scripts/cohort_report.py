"""The workflow's helpers: the QC record of a study, cohort folders for polyp-cad study, and the cohort report
(Markdown and CSV) that lists every study with its outcome: ok (with its QC), failed (with detect's one-line
reason) or not run."""
import csv
import io
import json
import os
import re

PROGRESS = re.compile(r"^[a-z-]+( [0-9]+/[0-9]+ [^:]*)?: [a-z -]+ [0-9]+%$")


def _link(target, name):
    target = os.path.abspath(target)
    if os.path.islink(name) and os.readlink(name) == target:
        return
    if os.path.lexists(name):
        os.remove(name)
    os.symlink(target, name)


def make_cohort_folder(folder, studies, rows, results):
    """A cohort folder as polyp-cad study reads one: per study dicom/, its annotations (truth.json for a phantom)
    and detect/, all links.  A study folder of links left from an earlier sheet that no longer lists it is taken
    away (the study would evaluate it); nothing else in the folder is touched."""
    os.makedirs(folder, exist_ok=True)
    for name in os.listdir(folder):
        scan = os.path.join(folder, name)
        if name not in studies and os.path.isdir(scan) and not os.path.islink(scan):
            entries = [os.path.join(scan, e) for e in os.listdir(scan)]
            if all(os.path.islink(e) for e in entries):
                for e in entries:
                    os.remove(e)
                os.rmdir(scan)
    for study in studies:
        row = rows[study]
        scan = os.path.join(folder, study)
        os.makedirs(scan, exist_ok=True)
        _link(row["dicom"], os.path.join(scan, "dicom"))
        annotations = row["annotations"]
        name = os.path.basename(annotations) if os.path.basename(annotations) == "truth.json" else (
            "annotations.json" if annotations.lower().endswith(".json") else "annotations.csv")
        _link(annotations, os.path.join(scan, name))
        _link(os.path.join(results, "studies", study, "detect"), os.path.join(scan, "detect"))


def messages_of(log):
    """What detect said on standard error (its --quiet log), progress lines left out: its warnings (the reader's
    among them), notes and, when it failed, its one-line reason last."""
    if not os.path.exists(log):
        return []
    with open(log, encoding="utf-8", errors="replace") as f:
        return [line.strip() for line in f if line.strip() and not PROGRESS.match(line.strip())]


def _reason(log):
    messages = messages_of(log)
    return messages[-1] if messages else ""


def write_qc(study, detect, detect_log, out, version, dicom):
    """The QC record of one study (rule qc): lumen found, candidates and marks, cleansing, detect's messages, and
    the provenance of the result (polyp-cad version, detect's parameters, model and command line)."""
    with open(os.path.join(detect, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(detect, ".polyp-cad-manifest.json")) as f:
        manifest = json.load(f)
    counts = summary.get("counts", {})
    cleansing = summary.get("cleansing", {})
    record = {
        "study": study,
        "status": "ok",
        "input": dicom,
        "series_instance_uid": manifest.get("series_instance_uid", ""),
        "lumen_found": counts.get("lumen_voxels", 0) > 0,
        "lumen_voxels": counts.get("lumen_voxels", 0),
        "candidates": counts.get("candidates", 0),
        "marks": counts.get("marks", 0),
        "cleansed_volume_ml": cleansing.get("cleansed_volume_ml", 0.0) if cleansing.get("ran") else 0.0,
        "seconds": summary.get("seconds", {}).get("total"),
        "messages": messages_of(detect_log),
        "provenance": {
            "polyp_cad": version,
            "result_version": manifest.get("version", ""),
            "command_line": manifest.get("command_line", []),
            "parameters": summary.get("parameters", {}),
            "model": summary.get("parameters", {}).get("model", ""),
        },
    }
    _write_atomically(out, json.dumps(record, indent=1) + "\n")
    return record


def _outcome(results, study):
    qc = os.path.join(results, "studies", study, "qc.json")
    if os.path.exists(qc):
        with open(qc) as f:
            return dict(json.load(f), study=study)
    log = os.path.join(results, "logs", "detect", study + ".log")
    if os.path.isdir(os.path.join(results, "studies", study, "detect")):
        return {"study": study, "status": "not run", "reason": "detect finished; its QC did not run"}
    reason = _reason(log)
    if reason:
        return {"study": study, "status": "failed", "reason": reason}
    return {"study": study, "status": "not run", "reason": "not reached (stopped before it, or a job it needs failed)"}


def _write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def _study_lines(results, final):
    table = os.path.join(results, "study", "table.txt")
    if not os.path.exists(table):
        why = "" if final else " (it waits for every evaluated study: mend or remove the failed ones and run again)"
        return ["The cohort study has not run%s." % why]
    with open(table) as f:
        return ["The cohort study (`study/`: table.txt, study.json, froc_6mm.csv, index.html):", "", "```"] + [
            line.rstrip("\n") for line in f] + ["```"]


def write(results, rows, evaluated, training, version, config, final):
    """Writes RESULTS/cohort-report.md and RESULTS/cohort-report.csv from what the run left behind."""
    os.makedirs(results, exist_ok=True)
    outcomes = [_outcome(results, study) for study in rows]
    failed = [o for o in outcomes if o["status"] != "ok"]
    columns = ["study", "role", "status", "reason", "candidates", "marks", "lumen_found", "cleansed_volume_ml",
               "messages", "input"]
    table = io.StringIO(newline="")
    w = csv.writer(table)
    w.writerow(columns)
    for o in outcomes:
        row = dict(o, role=rows[o["study"]]["role"], input=rows[o["study"]]["dicom"],
                   messages=" | ".join(o.get("messages", [])))
        w.writerow([row.get(c, "") for c in columns])
    _write_atomically(os.path.join(results, "cohort-report.csv"), table.getvalue())
    lines = ["# Cohort report", "",
             "%s; %d studies (%d evaluated, %d for training); %d ok, %d failed or not run.%s" % (
                 version, len(rows), len(evaluated), len(training), len(outcomes) - len(failed), len(failed),
                 "" if final else "  The run stopped with errors."), ""]
    if failed:
        lines += ["## Studies that failed or did not run", ""]
        lines += ["- **%s** (%s): %s" % (o["study"], o["status"], o["reason"]) for o in failed] + [""]
    lines += ["## Studies", "", "| study | role | status | lumen | candidates | marks | cleansed mL | detect's messages |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for o in outcomes:
        ok = o["status"] == "ok"
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            o["study"], rows[o["study"]]["role"], o["status"],
            ("found" if o["lumen_found"] else "not found") if ok else "", o.get("candidates", "") if ok else "",
            o.get("marks", "") if ok else "", "%.1f" % o["cleansed_volume_ml"] if ok else "",
            "<br>".join(o.get("messages", [])) if ok else ""))
    lines += [""] + _study_lines(results, final) + [""]
    if training:
        lines += ["Model trained on the %d train rows: `model.json` (its provenance lists them)." % len(training), ""]
    settings = {k: config[k] for k in ("cohort", "detect", "study", "train") if k in config}
    lines += ["## Provenance", "", "- program: %s" % version, "- settings: `%s`" % json.dumps(settings, sort_keys=True),
              "- per study: `qc/<study>.json` (detect's parameters, its model and command line), detect's own "
              "`summary.json` and `.polyp-cad-manifest.json`; logs in `logs/`.", ""]
    _write_atomically(os.path.join(results, "cohort-report.md"), "\n".join(lines))

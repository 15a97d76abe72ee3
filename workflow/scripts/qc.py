"""Per-study QC record (rule qc): lumen found, candidates and marks, cleansing, what detect said on standard error
(the reader's warnings among it), and the provenance of the result (polyp-cad version, detect's parameters and
model).  Run by Snakemake (`snakemake` is the rule's object)."""
import json
import os
import re

# detect's progress lines ("detect: streamlines 40%") are left out; with --quiet what remains are its warnings
# (the reader's among them) and notes.
PROGRESS = re.compile(r"^[a-z-]+( [0-9]+/[0-9]+ [^:]*)?: [a-z -]+ [0-9]+%$")


def messages_of(log):
    if not os.path.exists(log):
        return []
    with open(log, encoding="utf-8", errors="replace") as f:
        return [line.strip() for line in f if line.strip() and not PROGRESS.match(line.strip())]


def main(study, detect, log, out, version, dicom, log_path):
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
        "messages": messages_of(log),
        "provenance": {
            "polyp_cad": version,
            "result_version": manifest.get("version", ""),
            "command_line": manifest.get("command_line", []),
            "parameters": summary.get("parameters", {}),
            "model": summary.get("parameters", {}).get("model", ""),
        },
    }
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    os.replace(tmp, out)
    with open(log_path, "w") as f:
        f.write("qc %s: lumen %s, %d candidates, %d marks\n" % (
            study, "found" if record["lumen_found"] else "not found", record["candidates"], record["marks"]))


main(snakemake.wildcards.study, snakemake.input.detect, snakemake.params.detect_log, snakemake.output[0], snakemake.params.version,
     snakemake.params.dicom, snakemake.log[0])

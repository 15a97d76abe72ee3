# The cohort: reading and checking the cohort sheet (or making the demo's), paths and the polyp-cad program.
import csv
import os
import re
import shutil
import subprocess
import sys

import jsonschema
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

sys.path.insert(0, os.path.join(workflow.basedir, "scripts"))
import cohort_report  # noqa: E402  (workflow/scripts/cohort_report.py)

def _from_command_line(section, key, kind):
    """--config detect='{threads: 4}' gives strings (Snakemake reads such values as plain YAML): typed here, so
    that the schema checks the value rather than its spelling."""
    value = config.get(section, {}).get(key)
    if isinstance(value, str):
        text = value.strip().lower()
        if kind is bool and text in ("true", "false"):
            config[section][key] = text == "true"
        elif kind is int and text.lstrip("-").isdigit():
            config[section][key] = int(text)


for _key, _kind in (("threads", int), ("mem_mb", int), ("runtime_min", int), ("sr", bool)):
    _from_command_line("detect", _key, _kind)
validate(config, os.path.join(workflow.basedir, "schemas", "config.schema.yaml"))

RESULTS = config["results"]
REPORT_MD = os.path.join(RESULTS, "cohort-report.md")


def find_polyp_cad():
    """The polyp-cad program: config polyp_cad, else the build tree beside this workflow, else the PATH."""
    given = config.get("polyp_cad", "")
    if given:
        return os.path.abspath(given) if os.sep in given else given
    built = os.path.normpath(os.path.join(workflow.basedir, "..", "build", "bin", "polyp-cad"))
    if os.access(built, os.X_OK):
        return built
    found = shutil.which("polyp-cad")
    if not found:
        raise WorkflowError("polyp-cad not found: build it (bash examples/build.sh), put it on PATH "
                            "or give --config polyp_cad=PATH")
    return found


POLYP_CAD = find_polyp_cad()


def polyp_cad_version():
    try:
        out = subprocess.run([POLYP_CAD, "--version"], capture_output=True, text=True, timeout=60)
        return out.stdout.strip() if out.returncode == 0 else "polyp-cad (version unknown)"
    except OSError as e:
        raise WorkflowError("cannot run %s: %s" % (POLYP_CAD, e))


VERSION = polyp_cad_version()


def read_cohort_sheet(path):
    """Rows of a cohort sheet (CSV): study_id, dicom, annotations (optional), role (optional: train or test).
    Relative paths are taken from the sheet's folder.  Each problem is one message naming the sheet's line."""
    if not os.path.isfile(path):
        raise WorkflowError("cohort sheet %s: no such file (give --config cohort=SHEET.csv or cohort=demo)" % path)
    base = os.path.dirname(os.path.abspath(path))
    with open(os.path.join(workflow.basedir, "schemas", "cohort.schema.yaml")) as f:
        schema = yaml.safe_load(f)
    studies = {}
    with open(path, newline="", encoding="utf-8-sig") as f:
        kept = [(n, line) for n, line in enumerate(f, start=1) if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.DictReader([line for _, line in kept])
    missing = {"study_id", "dicom"} - set(reader.fieldnames or [])
    if missing:
        raise WorkflowError("cohort sheet %s: the header lacks %s (columns: study_id,dicom[,annotations][,role])"
                            % (path, ", ".join(sorted(missing))))
    for index, row in enumerate(reader, start=1):
        number = kept[index][0]  # the row's line in the file
        row = {k.strip(): (v or "").strip() for k, v in row.items() if k is not None}
        try:
            jsonschema.validate({k: v for k, v in row.items() if v}, schema)
        except jsonschema.ValidationError as e:
            where = ".".join(map(str, e.path)) or "row"
            raise WorkflowError("cohort sheet %s, line %d: %s: %s" % (path, number, where, e.message))
        study = row["study_id"]
        if study in studies:
            raise WorkflowError("cohort sheet %s, line %d: study_id %s is given twice" % (path, number, study))
        absolute = lambda p: p and os.path.normpath(os.path.join(base, p))
        studies[study] = {"dicom": absolute(row["dicom"]), "annotations": absolute(row.get("annotations", "")),
                          "role": row.get("role", "") or "test", "phantom_seed": None}
    if not studies:
        raise WorkflowError("cohort sheet %s lists no study" % path)
    return studies


def demo_studies():
    """config cohort=demo: randomized phantom studies made by the workflow itself (rule phantom)."""
    studies = {}
    for i in range(int(config["demo_studies"])):
        study = "demo-%d" % (i + 1)
        folder = os.path.join(RESULTS, "demo", study)
        studies[study] = {"dicom": os.path.join(folder, "dicom"), "annotations": os.path.join(folder, "truth.json"),
                          "role": "test", "phantom_seed": int(config["demo_first_seed"]) + i}
    return studies


STUDIES = demo_studies() if config["cohort"] == "demo" else read_cohort_sheet(config["cohort"])
EVALUATED = [s for s, r in STUDIES.items() if r["annotations"] and r["role"] == "test"]
TRAINING = [s for s, r in STUDIES.items() if r["annotations"] and r["role"] == "train"]


wildcard_constraints:
    study="|".join(map(re.escape, STUDIES)) if STUDIES else "[^/]+",


def write_cohort_report(final):
    cohort_report.write(RESULTS, STUDIES, EVALUATED, TRAINING, VERSION, config, final)


def detect_input(wc):
    """What detect waits for: a demo study's phantom, or a site study's folder when it exists.  A missing folder
    is not an input (Snakemake would refuse the whole cohort): detect then fails on it alone, with the reason."""
    row = STUDIES[wc.study]
    if row["phantom_seed"] is not None:
        return [os.path.join(RESULTS, "demo", wc.study, "truth.json")]
    return [row["dicom"]] if os.path.isdir(row["dicom"]) else []


def cohort_inputs(studies):
    return {
        "detect": [os.path.join(RESULTS, "studies", s, "detect") for s in studies],
        "qc": [os.path.join(RESULTS, "studies", s, "qc.json") for s in studies],
    }


def study_model():
    """The model the test rows are scored with: one trained here on the train rows, else detect's."""
    if TRAINING:
        return os.path.join(RESULTS, "model.json")
    return os.path.abspath(config["detect"]["model"]) if config["detect"]["model"] else ""

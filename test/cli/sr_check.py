#!/usr/bin/python3
"""Checks polyp-cad's structured reports against marks.json, independently of polyp-cad's own reader.

  sr_check.py MARKS.json READ.json [READ.json ...]   the JSON of `polyp-cad sr-read` for each report
  sr_check.py --pydicom MARKS.json SR.dcm [SR.dcm ...]  the reports opened with pydicom

Every mark of marks.json, in its order, must come back from every report: the point within 0.01 mm, the
certainty within 0.1 % of 100 x the score, the diameter within 0.01 mm, the point's frame of reference that of
the series.  Prints one line per report and exits 1 on the first mismatch.
"""
import json
import math
import sys

POINT_MM, SCORE_PERCENT, DIAMETER_MM = 0.01, 0.1, 0.01


def code(item, sequence):
    entry = getattr(item, sequence, None)
    return (str(entry[0].CodeValue), str(entry[0].CodingSchemeDesignator)) if entry else (None, None)


def pydicom_findings(path):
    import pydicom

    data = pydicom.dcmread(path)
    findings = []

    def walk(node, finding):
        for item in getattr(node, "ContentSequence", []):
            concept = code(item, "ConceptNameCodeSequence")
            if (item.ValueType == "CODE" and concept == ("111059", "DCM")) or (
                item.ValueType == "CONTAINER" and concept == ("125007", "DCM")
            ):
                new = {"point": None, "score_percent": None, "diameter_mm": None, "frame_of_reference_uid": None}
                walk(item, new)
                findings.append(new)
                continue
            if finding is not None:
                if item.ValueType == "SCOORD3D" and item.GraphicType == "POINT" and finding["point"] is None:
                    finding["point"] = [float(v) for v in item.GraphicData]
                    finding["frame_of_reference_uid"] = str(item.ReferencedFrameOfReferenceUID)
                elif item.ValueType == "NUM" and concept == ("111012", "DCM"):
                    finding["score_percent"] = float(item.MeasuredValueSequence[0].NumericValue)
                elif item.ValueType == "NUM" and concept == ("81827009", "SCT"):
                    unit = code(item.MeasuredValueSequence[0], "MeasurementUnitsCodeSequence")
                    assert unit == ("mm", "UCUM"), unit
                    finding["diameter_mm"] = float(item.MeasuredValueSequence[0].NumericValue)
            walk(item, finding)

    walk(data, None)
    return {"file": path, "sop_class_uid": str(data.SOPClassUID), "findings": findings,
            "study_instance_uid": str(data.StudyInstanceUID)}


def compare(marks, report):
    name = report["file"]
    found = report["findings"]
    if len(found) != len(marks["marks"]):
        return "%s: %d findings, marks.json has %d marks" % (name, len(found), len(marks["marks"]))
    if report.get("study_instance_uid") != marks["study_instance_uid"]:
        return "%s: study %s, marks.json %s" % (name, report.get("study_instance_uid"), marks["study_instance_uid"])
    worst = [0.0, 0.0, 0.0]
    for mark, f in zip(marks["marks"], found):
        if f["point"] is None:
            return "%s: mark %d has no point" % (name, mark["id"])
        if f["frame_of_reference_uid"] != marks["frame_of_reference_uid"]:
            return "%s: mark %d in frame %s, the series is in %s" % (name, mark["id"], f["frame_of_reference_uid"],
                                                                  marks["frame_of_reference_uid"])
        worst[0] = max(worst[0], math.dist(f["point"], mark["position"]))
        worst[1] = max(worst[1], abs(f["score_percent"] - 100.0 * mark["score"]))
        worst[2] = max(worst[2], abs(f["diameter_mm"] - mark["diameter_mm"]))
    if worst[0] > POINT_MM or worst[1] > SCORE_PERCENT or worst[2] > DIAMETER_MM:
        return "%s: worst point %.4g mm, score %.4g %%, diameter %.4g mm" % (name, *worst)
    print("%s: %d marks, worst point %.2g mm, score %.2g %%, diameter %.2g mm" % (name, len(found), *worst))
    return None


def main(argv):
    use_pydicom = argv[:1] == ["--pydicom"]
    if use_pydicom:
        argv = argv[1:]
    with open(argv[0]) as f:
        marks = json.load(f)
    for path in argv[1:]:
        if use_pydicom:
            report = pydicom_findings(path)
        else:
            with open(path) as f:
                report = json.load(f)
        problem = compare(marks, report)
        if problem:
            print("MISMATCH " + problem)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

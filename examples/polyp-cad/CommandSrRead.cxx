/*=========================================================================
 *
 *  LinesOfCurvature: lines of curvature for polyp detection in CT colonography.
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *=========================================================================*/
// polyp-cad sr-read: the findings of a DICOM structured report (Colon CAD SR or TID 1500) as JSON.
#include "Commands.h"
#include "itkCadStructuredReport.h"
#include "itkJsonValue.h"

#include <cmath>
#include <iostream>

namespace polypcad {

int
RunSrRead(const std::vector<std::string> & arguments)
{
  using namespace itk::LinesOfCurvature;
  CommandLine cli(
    "sr-read",
    "polyp-cad sr-read SR.dcm: prints the findings of a DICOM structured report as JSON: every Single\n"
    "Image Finding of a Colon CAD SR and every Measurement Group of a TID 1500 report, with its SCOORD3D\n"
    "point (mm), the point's frame of reference, the diameter (mm), the Certainty of Finding (%) and the\n"
    "tracking identifiers; and the report's identity (SOP class and instance, study, series, title,\n"
    "template, equipment, the image set's frame of reference, the instances it references).  The tree is\n"
    "read with DCMTK's dcmdata, item by item, not with the code that writes polyp-cad's reports.");
  cli.AddOption("sr", "SR.dcm", "the report (the same as the first argument)");
  std::vector<std::string> rest = arguments;
  if (!rest.empty() && rest.front().rfind("--", 0) != 0)
  {
    rest.insert(rest.begin(), "--sr");
  }
  if (!cli.Parse(rest))
  {
    std::cout << cli.Usage();
    return 0;
  }
  const std::string       file = cli.Require("sr");
  const CadReportContents report = ReadCadStructuredReport(file);
  auto                    text = [](const std::string & s) { return JsonValue::MakeString(s); };
  auto                    number = [](double v) { return std::isfinite(v) ? JsonValue::MakeNumber(v) : JsonValue(); };
  JsonValue               out = JsonValue::MakeObject();
  out.Set("file", text(file));
  out.Set("sop_class_uid", text(report.SOPClassUID));
  out.Set("kind",
          text(report.SOPClassUID == "1.2.840.10008.5.1.4.1.1.88.69" ? "colon-cad-sr"
               : report.TemplateIdentifier == "1500"                 ? "measurement-report"
                                                                     : "other"));
  out.Set("sop_instance_uid", text(report.SOPInstanceUID));
  out.Set("study_instance_uid", text(report.StudyInstanceUID));
  out.Set("series_instance_uid", text(report.SeriesInstanceUID));
  out.Set("series_description", text(report.SeriesDescription));
  out.Set("modality", text(report.Modality));
  out.Set("manufacturer", text(report.Manufacturer));
  out.Set("manufacturer_model_name", text(report.ManufacturerModelName));
  out.Set("software_versions", text(report.SoftwareVersions));
  out.Set("title", text(report.Title));
  out.Set("template", text(report.TemplateIdentifier));
  out.Set("frame_of_reference_uid", text(report.FrameOfReferenceUID));
  auto list = [&text](const std::vector<std::string> & uids) {
    JsonValue a = JsonValue::MakeArray();
    for (const auto & u : uids)
    {
      a.Append(text(u));
    }
    return a;
  };
  out.Set("image_references", list(report.ImageReferences));
  out.Set("evidence_instances", list(report.EvidenceInstances));
  JsonValue findings = JsonValue::MakeArray();
  for (const auto & f : report.Findings)
  {
    JsonValue j = JsonValue::MakeObject();
    j.Set("kind", text(f.Kind));
    JsonValue code = JsonValue::MakeObject();
    code.Set("value", text(f.FindingCode));
    code.Set("scheme", text(f.FindingScheme));
    code.Set("meaning", text(f.FindingMeaning));
    j.Set("finding", code);
    j.Set("tracking_identifier", text(f.TrackingIdentifier));
    j.Set("tracking_uid", text(f.TrackingUID));
    if (f.HasPoint)
    {
      JsonValue p = JsonValue::MakeArray();
      for (const double v : f.Point)
      {
        p.Append(number(v));
      }
      j.Set("point", p);
    }
    else
    {
      j.Set("point", JsonValue());
    }
    j.Set("frame_of_reference_uid", text(f.FrameOfReferenceUID));
    j.Set("diameter_mm", number(f.DiameterMm));
    j.Set("score_percent", number(f.CertaintyPercent));
    findings.Append(j);
  }
  out.Set("findings", findings);
  std::cout << out.Write() << std::endl;
  return 0;
}

} // namespace polypcad

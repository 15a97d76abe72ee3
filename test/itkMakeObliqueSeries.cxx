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
// Writes a randomized phantom turned to an oblique orientation as a DICOM series, for the tests of the
// structured reports: a frame error (axes swapped, a sign lost, the index taken for the position) cannot hide in
// a scan whose direction cosines are neither the identity nor a permutation of it.
//   itkMakeObliqueSeries SEED STRATUM MAX_MILLION_VOXELS OUTDIR
// OUTDIR/dicom/ is the series (PatientPosition from the drawn conditions), OUTDIR/truth.json lists the polyps'
// centres (LPS mm, turned with the scan) and diameters.  The scene is the phantom of `polyp-cad phantom --randomize`
// turned as a rigid body about the origin: 25 degrees about z after 20 degrees about x.
#include "itkColonPhantomImageSource.h"
#include "itkDicomSeriesWriter.h"
#include "itkAtomicFileWriter.h"
#include "itkJsonValue.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  using namespace itk::LinesOfCurvature;
  if (argc != 5)
  {
    std::cerr << "usage: itkMakeObliqueSeries SEED STRATUM MAX_MILLION_VOXELS OUTDIR" << std::endl;
    return 2;
  }
  try
  {
    const auto seed = static_cast<std::uint64_t>(std::strtoull(argv[1], nullptr, 10));
    using Source = itk::ColonPhantomImageSource<CTImageType>;
    auto source = Source::New();
    source->SetConditions(DrawPhantomConditions(seed, argv[2], std::atof(argv[3]) * 1e6));
    source->Update();
    CTImageType::Pointer image = source->GetOutput();

    const double               pi = 3.14159265358979323846, a = 20.0 * pi / 180.0, b = 25.0 * pi / 180.0;
    CTImageType::DirectionType rx, rz;
    rx.SetIdentity();
    rz.SetIdentity();
    rx(1, 1) = std::cos(a);
    rx(1, 2) = -std::sin(a);
    rx(2, 1) = std::sin(a);
    rx(2, 2) = std::cos(a);
    rz(0, 0) = std::cos(b);
    rz(0, 1) = -std::sin(b);
    rz(1, 0) = std::sin(b);
    rz(1, 1) = std::cos(b);
    const CTImageType::DirectionType turn = rz * rx;
    auto                             turned = [&turn](const std::array<double, 3> & p) {
      std::array<double, 3> q{};
      for (unsigned r = 0; r < 3; ++r)
      {
        for (unsigned c = 0; c < 3; ++c)
        {
          q[r] += turn(r, c) * p[c];
        }
      }
      return q;
    };
    const CTImageType::PointType origin = image->GetOrigin();
    const auto                   o = turned({ { origin[0], origin[1], origin[2] } });
    image->SetOrigin(CTImageType::PointType(o.data()));
    image->SetDirection(turn * image->GetDirection());

    const std::string  out = argv[4];
    DicomSeriesOptions options;
    options.PatientID = "LOC-OBLIQUE-" + std::to_string(seed);
    options.SeriesDescription = std::string("oblique colon phantom seed ") + argv[1] + " " + argv[2];
    if (const auto * conditions = source->GetModel().GetConditions())
    {
      options.SliceThickness = conditions->SliceThickness;
      options.PatientPosition = std::string(conditions->FeetFirst ? "FF" : "HF") + (conditions->Prone ? "P" : "S");
    }
    WriteCTDicomSeries(image, out + "/dicom", options);

    JsonValue truth = JsonValue::MakeObject();
    truth.Set("patient_position", JsonValue::MakeString(options.PatientPosition));
    JsonValue rotation = JsonValue::MakeArray();
    for (unsigned r = 0; r < 3; ++r)
    {
      JsonValue row = JsonValue::MakeArray();
      for (unsigned c = 0; c < 3; ++c)
      {
        row.Append(JsonValue::MakeNumber(turn(r, c)));
      }
      rotation.Append(row);
    }
    truth.Set("rotation", rotation);
    JsonValue polyps = JsonValue::MakeArray();
    for (const auto & p : source->GetModel().GetPolyps())
    {
      JsonValue entry = JsonValue::MakeObject();
      JsonValue centre = JsonValue::MakeArray();
      for (const double v : turned(p.Centre))
      {
        centre.Append(JsonValue::MakeNumber(v));
      }
      entry.Set("centre", centre);
      entry.Set("diameter", JsonValue::MakeNumber(p.Diameter));
      polyps.Append(entry);
    }
    truth.Set("polyps", polyps);
    WriteTextFileAtomically(out + "/truth.json", truth.Write());
    std::cerr << "itkMakeObliqueSeries: " << out << "/dicom (" << options.PatientPosition << ", "
              << source->GetModel().GetPolyps().size() << " polyps)" << std::endl;
  }
  catch (const std::exception & e)
  {
    std::cerr << "itkMakeObliqueSeries: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

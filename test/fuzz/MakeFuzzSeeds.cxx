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
// Writes the seed corpora of the fuzz harnesses, one folder per harness, from the project's own writers:
//   locFuzzSeeds OUTDIR  ->  OUTDIR/{DicomFile,PointsCsv,TruthJson,ModelJson,CommandLine}/...
// DICOM: the slices of a small CT series written by WriteCTDicomSeries, and one of them deflated;
// truth.json: the phantom model's truth of two scenes; the model: the built-in scoring model; CSV and
// command lines: typical inputs.
#include "itkColonPhantomModel.h"
#include "itkDicomSeriesWriter.h"
#include "itkPolypCadPipeline.h"
#include "gdcmFileExplicitFilter.h"
#include "gdcmReader.h"
#include "gdcmWriter.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

namespace {
void
Write(const std::string & file, const std::string & text)
{
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out)
  {
    throw std::runtime_error(file + ": cannot write");
  }
}
/** `from` rewritten by GDCM in the deflated transfer syntax (explicit VR little endian, deflated). */
void
WriteDeflated(const std::string & from, const std::string & to)
{
  gdcm::Reader reader;
  reader.SetFileName(from.c_str());
  if (!reader.Read())
  {
    throw std::runtime_error(from + ": GDCM cannot read it");
  }
  gdcm::FileExplicitFilter toExplicit;
  toExplicit.SetFile(reader.GetFile());
  if (!toExplicit.Change())
  {
    throw std::runtime_error(from + ": cannot be made explicit VR");
  }
  reader.GetFile().GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::DeflatedExplicitVRLittleEndian);
  gdcm::Writer writer;
  writer.SetFile(reader.GetFile());
  writer.SetFileName(to.c_str());
  if (!writer.Write())
  {
    throw std::runtime_error(to + ": GDCM cannot write it");
  }
}
} // namespace

int
main(int argc, char * argv[])
{
  namespace fs = std::filesystem;
  using namespace itk::LinesOfCurvature;
  if (argc != 2)
  {
    std::cerr << "usage: locFuzzSeeds OUTDIR" << std::endl;
    return 2;
  }
  const std::string out = argv[1];
  try
  {
    for (const char * h : { "DicomFile", "PointsCsv", "TruthJson", "ModelJson", "CommandLine" })
    {
      fs::create_directories(out + "/" + h);
    }
    // Points.
    Write(out + "/PointsCsv/points.csv", "x,y,z\n12.5,-3,40\n0,0,0\n");
    Write(out + "/PointsCsv/columns.csv", "# probe points\nid,z,y,x,label\n1,1e-3,-2.5E2,7,a\n\n2,3,4,5,b\r\n");
    // Truth of two small phantoms (with and without fluid).
    for (int seed : { 1, 2 })
    {
      ColonPhantomParameters p;
      p.Seed = static_cast<std::uint64_t>(seed);
      p.Size = { { 96, 96, 80 } };
      p.Spacing = { { 1.6, 1.6, 2.0 } };
      p.FluidDepth = seed == 2 ? 10.0 : 0.0;
      const ColonPhantomModel model(p);
      Write(out + "/TruthJson/truth" + std::to_string(seed) + ".json", model.TruthJson());
    }
    // The built-in scoring model.
    Write(out + "/ModelJson/default.json", DefaultPolypModel().ToJson().Write()); // beyond -max_len: truncated
    // A small boosted-trees model within the fuzzers' input size: a tree of two levels and a stump.
    Write(out + "/ModelJson/trees.json",
          R"({"type": "boosted-trees", "features": ["mean_cv", "interior_contrast_hu^2"], "mean": [0.2, 900],)"
          R"( "scale": [0.1, 400], "weights": [0, 0], "bias": -1.5, "trees": [{"feature": "mean_cv", "threshold":)"
          R"( 0.3, "below": {"feature": "interior_contrast_hu^2", "threshold": 2500, "below": 0.4, "above": -0.2},)"
          R"( "above": -0.3}, {"feature": "interior_contrast_hu^2", "threshold": 90000, "below": 0.1, "above": -1}],)"
          R"( "operating_points": [{"false_positives_per_scan": 1, "threshold": 0.3, "sensitivity_6mm": 0.5}],)"
          R"( "default_false_positives_per_scan": 1})");
    // Command lines (one argument per line).
    Write(out + "/CommandLine/detect.txt", "--dicom\nscan/dicom\n--sigma\n2.5\n--threads\n2\n--quiet");
    Write(out + "/CommandLine/inline.txt",
          "--image=volume.nrrd\n--center\n1,2.5,-3\n--interpolation=cubic\n--iso\n-650");
    Write(out + "/CommandLine/help.txt", "--help\n--max-memory\n4G");
    // DICOM: the slices of a small CT series.
    {
      auto                  image = CTImageType::New();
      CTImageType::SizeType size = { { 12, 10, 3 } };
      image->SetRegions(size);
      CTImageType::SpacingType spacing;
      spacing[0] = 0.7;
      spacing[1] = 0.7;
      spacing[2] = 1.25;
      image->SetSpacing(spacing);
      image->Allocate();
      float * v = image->GetBufferPointer();
      for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
      {
        v[n] = (n % 7 == 0) ? -1000.0f : static_cast<float>(n % 97) - 40.0f;
      }
      const std::string series = out + "/.series";
      // Fixed UIDs and date: the seeds are the same bytes on every machine.
      DicomSeriesOptions options;
      options.StudyInstanceUID = "2.25.187391146525046721902817346551";
      options.SeriesInstanceUID = "2.25.187391146525046721902817346551.1";
      options.FrameOfReferenceUID = "2.25.187391146525046721902817346551.2";
      options.SOPInstanceUIDRoot = "2.25.187391146525046721902817346551.1";
      options.SeriesDateTime = "20260101120000";
      WriteCTDicomSeries(image, series, options);
      for (unsigned int n = 1; n <= size[2]; ++n)
      {
        char name[32];
        std::snprintf(name, sizeof(name), "/IM%05u.dcm", n);
        fs::copy_file(
          series + name, out + "/DicomFile/slice" + std::to_string(n) + ".dcm", fs::copy_options::overwrite_existing);
      }
      // The first slice once more, deflated (1.2.840.10008.1.2.1.99).
      WriteDeflated(out + "/DicomFile/slice1.dcm", out + "/DicomFile/slice1-deflated.dcm");
      fs::remove_all(series);
    }
  }
  catch (const std::exception & e)
  {
    std::cerr << "locFuzzSeeds: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

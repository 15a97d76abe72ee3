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
// polyp-cad phantom: a synthetic CT colonography scan with known polyps (DICOM series or NRRD) + truth.json.
#include "Commands.h"
#include "itkColonPhantomImageSource.h"
#include "itkDicomSeriesWriter.h"
#include "itkImageFileWriter.h"
#include "itkAtomicOutputFolder.h"
#include "itksys/SystemTools.hxx"

#include <chrono>
#include <cmath>
#include <iostream>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;
using PhantomSource = itk::ColonPhantomImageSource<CTImageType>;

CommandLine
PhantomCommandLine()
{
  CommandLine cli("phantom",
                  "A synthetic CT colonography scan: a colon segment with haustral folds, sessile, pedunculated and\n"
                  "flat polyps, stool balls (some tagged), wall bumps and a rectal tube, partial volume and noise.\n"
                  "Writes DIR/dicom/ (one CT file per slice) or DIR/volume.nrrd, and DIR/truth.json; the folder\n"
                  "appears whole, with a manifest (.polyp-cad-manifest.json).  An existing DIR is written only when\n"
                  "it holds nothing but an earlier phantom, and only the files that one lists are replaced.\n"
                  "With --randomize every condition of the scan (grid, orientation, position, blur, noise, anatomy,\n"
                  "lesions, mimics) is drawn from the seed within the ranges of a stratum (--list-strata), and\n"
                  "--polyps, --spacing, --size, --noise, --noise-correlation and --fluid are not used.");
  cli.AddOption("out", "DIR", "output folder (created if missing, with its parent folders)");
  AddForceOption(cli, "write into a DIR that holds other files (they are kept) or another command's result");
  cli.AddOption("seed", "N", "random seed: the same seed gives the same scan", "1");
  cli.AddOption("polyps", "N", "number of polyps (0..100)", "8");
  cli.AddOption("spacing", "SX,SY,SZ", "voxel spacing in mm", "0.77,0.77,1.6");
  cli.AddOption("size", "NX,NY,NZ", "volume size in voxels", "320,320,200");
  cli.AddOption("noise", "HU", "standard deviation of the noise (0 = none)", "20");
  cli.AddOption("noise-correlation", "MM", "in-plane correlation length of the noise (0 = white)", "0");
  cli.AddOption("fluid", "MM", "depth of tagged fluid (450 HU) pooled on the posterior wall (0 = none)", "0");
  cli.AddOption("format", "dicom|nrrd", "volume format", "dicom");
  cli.AddFlag("randomize", "draw the scan from the randomized phantom family");
  cli.AddOption("stratum", "NAME", "stratum of the randomized family (any: drawn from the seed)", "standard");
  cli.AddOption(
    "max-voxels", "MILLIONS", "voxel budget of a randomized scan (1..100; a smaller one shortens it)", "30");
  cli.AddFlag("list-strata", "print the strata of the randomized family, one a line, and exit");
  cli.AddFlag("dry", "with --randomize: the same scan without its tagged fluid (pools and filled stretch)");
  cli.AddFlag("untagged",
              "with --randomize: the same scan without any oral contrast (no fluid; tagged and coated stool and "
              "coated polyps plain)");
  AddMemoryOption(cli);
  return cli;
}

/** Refuses a --stratum the randomized family does not have, naming those it has. */
void
CheckStratumName(const std::string & stratum)
{
  bool known = false;
  for (const auto & s : PhantomStrata())
  {
    known |= s.Name == stratum;
  }
  if (!known)
  {
    std::string names;
    for (const auto & s : PhantomStrata())
    {
      names += (names.empty() ? "" : ", ") + s.Name;
    }
    throw UsageError("unknown --stratum \"" + stratum + "\" (known: " + names + "; see --list-strata)");
  }
}

/** The conditions of a randomized scan: drawn from the seed within the stratum, then (--dry, --untagged) without its
 * fluid, or without any oral contrast. */
ColonPhantomConditions
RandomizedConditions(const CommandLine & cli, long seed, const std::string & stratum, double budget)
{
  auto conditions = DrawPhantomConditions(static_cast<std::uint64_t>(seed), stratum, budget * 1e6);
  if (cli.Has("dry") || cli.Has("untagged"))
  {
    conditions.FluidDepth = 0.0;
    conditions.FilledLength = 0.0;
  }
  if (cli.Has("untagged"))
  {
    for (auto & st : conditions.Stool)
    {
      if (st.Composition != StoolComposition::Untagged)
      {
        st.Composition = StoolComposition::Untagged;
        st.HU = 0.0;
        st.CoatHU = st.CoatThickness = st.CoatHalfAngle = 0.0;
      }
    }
    for (auto & polyp : conditions.Polyps)
    {
      polyp.CoatHU = polyp.CoatThickness = polyp.CoatHalfAngle = 0.0;
    }
  }
  return conditions;
}

/** The volume into the folder: a DICOM series (dicom/) or a compressed NRRD file (volume.nrrd). */
void
WritePhantomVolume(PhantomSource & source, AtomicOutputFolder & folder, const std::string & format, long seed)
{
  if (format == "dicom")
  {
    DicomSeriesOptions options;
    options.PatientID = "LOC-PHANTOM-" + std::to_string(seed);
    options.SeriesDescription = "colon phantom seed " + std::to_string(seed);
    if (const auto * conditions = source.GetModel().GetConditions())
    {
      options.SliceThickness = conditions->SliceThickness;
      options.PatientPosition = std::string(conditions->FeetFirst ? "FF" : "HF") + (conditions->Prone ? "P" : "S");
      options.SeriesDescription += " " + conditions->Stratum;
    }
    WriteCTDicomSeries(source.GetOutput(), folder.File("dicom"), options);
  }
  else
  {
    AtomicFileWriter file(folder.File("volume.nrrd"));
    auto             writer = itk::ImageFileWriter<CTImageType>::New();
    writer->SetInput(source.GetOutput());
    writer->SetFileName(file.GetTemporaryPath());
    writer->SetImageIO(itk::ImageIOFactory::CreateImageIO("x.nrrd", itk::ImageIOFactory::IOFileModeEnum::WriteMode));
    writer->UseCompressionOn();
    writer->Update();
    file.Commit();
  }
}

/** The one line on standard error: grid, stratum and position, polyps and mimics, time, files. */
void
PrintPhantomSummary(PhantomSource & source, const std::string & out, const std::string & format, double seconds)
{
  const auto & model = source.GetModel();
  const auto   grid = source.GetOutput()->GetLargestPossibleRegion().GetSize();
  std::cerr << "polyp-cad phantom: " << grid[0] << " x " << grid[1] << " x " << grid[2] << " voxels";
  if (const auto * conditions = model.GetConditions())
  {
    std::cerr << " (stratum " << conditions->Stratum << ", " << PhantomPlaneName(conditions->Plane) << ", "
              << (conditions->Prone ? "prone" : "supine") << ", " << (conditions->FeetFirst ? "feet" : "head")
              << "-first)";
  }
  std::cerr << ", " << model.GetPolyps().size() << " polyps, " << model.GetMimics().size() << " mimics in " << seconds
            << " s -> " << out << (format == "dicom" ? "/dicom/" : "/volume.nrrd") << " and " << out << "/truth.json"
            << std::endl;
}
} // namespace


int
RunPhantom(const std::vector<std::string> & arguments)
{
  CommandLine cli = PhantomCommandLine();
  if (!cli.Parse(arguments))
  {
    std::cout << cli.Usage();
    return 0;
  }
  if (cli.Has("list-strata"))
  {
    for (const auto & s : PhantomStrata())
    {
      std::cout << s.Name << std::string(s.Name.size() < 15 ? 15 - s.Name.size() : 1, ' ') << s.Description << "\n";
    }
    return 0;
  }
  const bool        randomize = cli.Has("randomize");
  const std::string stratum = cli.Get("stratum");
  if (!randomize && stratum != "standard")
  {
    throw UsageError("--stratum needs --randomize");
  }
  CheckStratumName(stratum);
  const double      budget = cli.GetDouble("max-voxels", 1.0, 100.0);
  const std::string out = cli.Require("out");
  const long        seed = cli.GetInteger("seed", 0, 2147483647L);
  const long        polyps = cli.GetInteger("polyps", 0, 100);
  const auto        spacing = cli.GetTriple("spacing");
  const auto        size = cli.GetTriple("size");
  const double      noise = cli.GetDouble("noise", 0.0, 1000.0);
  const double      correlation = cli.GetDouble("noise-correlation", 0.0, 5.0);
  const double      fluid = cli.GetDouble("fluid", 0.0, 40.0);
  const std::string format = cli.GetChoice("format", { "dicom", "nrrd" });
  ApplyMemoryOption(cli);

  using Source = PhantomSource;
  auto                source = Source::New();
  Source::SizeType    sz;
  Source::SpacingType sp;
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (!(size[d] >= 8 && size[d] <= 4096 && size[d] == std::floor(size[d])))
    {
      throw UsageError("--size needs three whole numbers 8..4096");
    }
    if (!(spacing[d] >= 0.05 && spacing[d] <= 10.0))
    {
      throw UsageError("--spacing needs three numbers 0.05..10 (mm)");
    }
    sz[d] = static_cast<itk::SizeValueType>(size[d]);
    sp[d] = spacing[d];
  }
  source->SetSeed(static_cast<std::uint64_t>(seed));
  source->SetNumberOfPolyps(static_cast<unsigned int>(polyps));
  source->SetSize(sz);
  source->SetSpacing(sp);
  source->SetNoiseSigma(noise);
  source->SetNoiseCorrelation(correlation);
  source->SetFluidDepth(fluid);
  for (const char * flag : { "dry", "untagged" })
  {
    if (cli.Has(flag) && !randomize)
    {
      throw UsageError(std::string("--") + flag + " needs --randomize");
    }
  }
  if (randomize)
  {
    source->SetConditions(RandomizedConditions(cli, seed, stratum, budget));
  }

  // The folder's parents are made now; the folder itself appears whole at the end.
  const std::string parent = itksys::SystemTools::GetParentDirectory(out);
  if (!parent.empty() && !itksys::SystemTools::FileIsDirectory(parent) && !itksys::SystemTools::MakeDirectory(parent))
  {
    itkGenericExceptionMacro(<< out << ": cannot create the output folder");
  }
  CheckOutputs(cli, {}, "out");
  AtomicOutputFolder folder(out, ResultFolderOptions(cli, "phantom", ""));
  const auto         start = std::chrono::steady_clock::now();
  source->Update();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WritePhantomVolume(*source, folder, format, seed);
  source->WriteTruth(folder.File("truth.json"));
  folder.Commit();
  PrintPhantomSummary(*source, out, format, seconds);
  return 0;
}

} // namespace polypcad

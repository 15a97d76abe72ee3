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
#include "Commands.h"
#include "itksys/SystemTools.hxx"

#include <sstream>
#include "itkMemoryBudget.h"

#include <iostream>

namespace polypcad {

void
AddVolumeOptions(CommandLine & cli)
{
  cli.AddOption("image", "IMG", "input volume: any file ITK reads (.nrrd, .mha, .nii.gz) or a DICOM series folder");
  cli.AddOption("dicom", "DIR", "input DICOM series folder");
  cli.AddOption("series", "UID", "with --dicom: the series to read (default: the CT series with the most slices)");
  AddMemoryOption(cli);
}

void
AddMemoryOption(CommandLine & cli)
{
  const auto megabytes = itk::LinesOfCurvature::DefaultMemoryBudget() >> 20;
  cli.AddOption("max-memory",
                "SIZE",
                "memory budget (4G, 512M; a plain number is MB): larger volumes are refused before they are "
                "allocated (default: half the physical memory, here " +
                  std::to_string(megabytes) + "M)");
}

void
ApplyMemoryOption(const CommandLine & cli)
{
  if (cli.Has("max-memory"))
  {
    try
    {
      itk::LinesOfCurvature::SetMemoryBudget(itk::LinesOfCurvature::ParseMemorySize(cli.Get("max-memory")));
    }
    catch (const itk::ExceptionObject & e)
    {
      throw UsageError("--max-memory: " + std::string(e.GetDescription()));
    }
  }
}

void
AddTerminationOption(CommandLine & cli)
{
  cli.AddOption("termination",
                "paper|closure",
                "how a line meets itself: goes on until it retraces itself (paper) or ends where it first closes",
                "paper");
}

itk::LinesOfCurvature::TerminationRule
ReadTerminationOption(const CommandLine & cli)
{
  return GetNamed(cli, "termination", itk::LinesOfCurvature::TerminationNames());
}

std::string
DenseMaterialWarning(const std::string &                                command,
                     const itk::LinesOfCurvature::CTVolumeCheckResult & input,
                     double                                             ceiling,
                     std::size_t                                        dropped)
{
  std::ostringstream m;
  m << "polyp-cad " << command << ": warning: " << input.DenseVoxels << " voxel" << (input.DenseVoxels == 1 ? "" : "s")
    << " at or above " << ceiling << " HU (metal or saturated data; the first at " << input.FirstDenseVoxel[0] << ", "
    << input.FirstDenseVoxel[1] << ", " << input.FirstDenseVoxel[2] << " mm): " << dropped << " candidate"
    << (dropped == 1 ? "" : "s") << " touching them dropped";
  return m.str();
}

itk::LinesOfCurvature::CTImageType::Pointer
ReadVolume(const CommandLine & cli, std::ostream * log)
{
  if (cli.Has("image") == cli.Has("dicom"))
  {
    throw UsageError("give exactly one of --image IMG and --dicom DIR");
  }
  if (cli.Has("dicom") && itksys::SystemTools::FileExists(cli.Get("dicom")) &&
      !itksys::SystemTools::FileIsDirectory(cli.Get("dicom")))
  {
    // One slice is not a scan: the series is the folder of its files.
    const std::string folder = itksys::SystemTools::GetFilenamePath(cli.Get("dicom"));
    throw UsageError("--dicom " + cli.Get("dicom") + " is a file: give the folder holding the series' files (" +
                     (folder.empty() ? std::string(".") : folder) + "), or --image for a volume in one file");
  }
  ApplyMemoryOption(cli);
  itk::LinesOfCurvature::CTReadOptions options;
  options.SeriesUID = cli.Get("series");
  options.Log = log;
  return itk::LinesOfCurvature::ReadCTVolume(cli.Has("image") ? cli.Get("image") : cli.Get("dicom"), options);
}

} // namespace polypcad

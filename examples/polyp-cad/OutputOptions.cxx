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
// The output policy on the command line (itkOutputFolderPolicy.h): --force, the checks every command makes
// on its outputs before it runs, and the manifest record of a result folder.
#include "Commands.h"
#include "itkAtomicFileWriter.h"
#include "itkOutputFolderPolicy.h"
#include "itkPolypCadApplication.h"
#include "itkMetaDataObject.h"

#include <iostream>
#include <utility>

#ifndef POLYP_CAD_VERSION
#  define POLYP_CAD_VERSION "unknown"
#endif

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;

/** The options naming what a run reads. */
const char * const InputOptions[] = { "image",  "dicom",   "cohort", "train-cohort", "candidates-from",
                                      "points", "centers", "truth",  "model" };

std::string
Prefix(const CommandLine & cli)
{
  return "polyp-cad " + cli.GetCommand() + ": ";
}
} // namespace

void
AddForceOption(CommandLine & cli, const std::string & help)
{
  cli.AddFlag("force", help);
}

void
CheckOutputs(const CommandLine & cli, const std::vector<std::string> & fileOptions, const std::string & folderOption)
{
  std::vector<std::pair<std::string, std::string>> outputs; // option, path
  if (!folderOption.empty())
  {
    outputs.emplace_back(folderOption, cli.Require(folderOption));
  }
  for (const auto & option : fileOptions)
  {
    if (cli.Has(option) && !cli.Get(option).empty())
    {
      outputs.emplace_back(option, cli.Get(option));
    }
  }
  // No output is, holds or lies inside what the run reads, nor is it another output of the run.
  for (std::size_t o = 0; o < outputs.size(); ++o)
  {
    const std::string named = "--" + outputs[o].first + " " + outputs[o].second;
    for (const char * input : InputOptions)
    {
      if (!cli.Has(input) || cli.Get(input).empty())
      {
        continue;
      }
      const std::string source = " (--" + std::string(input) + " " + cli.Get(input) + ")";
      switch (ComparePaths(outputs[o].second, cli.Get(input)))
      {
        case PathOverlap::Apart:
          break;
        case PathOverlap::Same:
          throw UsageError(named + " is the input" + source);
        case PathOverlap::Inside:
          throw UsageError(named + " lies inside the input folder" + source);
        case PathOverlap::Contains:
          throw UsageError(named + " contains the input" + source);
      }
    }
    for (std::size_t p = 0; p < o; ++p)
    {
      const PathOverlap overlap = ComparePaths(outputs[o].second, outputs[p].second);
      if (overlap != PathOverlap::Apart)
      {
        throw UsageError(named + (overlap == PathOverlap::Same ? " is also " : " overlaps ") + "--" + outputs[p].first +
                         " " + outputs[p].second);
      }
    }
  }
  const bool force = cli.Has("force");
  for (const auto & [option, path] : outputs)
  {
    if (option == folderOption)
    {
      OutputFolderOptions options;
      options.Force = force;
      CheckOutputFolder(path, options);
      continue;
    }
    CheckOutputFile(path, force);
  }
  // Every check passed: the files are written by this run.
  for (const auto & [option, path] : outputs)
  {
    if (option != folderOption)
    {
      if (!force)
      {
        ExpectNewOutputFile(path);
      }
      RemoveStaleTemporaries(path, &std::cerr, Prefix(cli));
    }
  }
}

OutputFolderOptions
ResultFolderOptions(const CommandLine &                        cli,
                    const std::string &                        kind,
                    const std::string &                        input,
                    const itk::LinesOfCurvature::CTImageType * image)
{
  OutputFolderOptions options;
  options.Force = cli.Has("force");
  options.Log = &std::cerr;
  options.LogPrefix = Prefix(cli);
  OutputManifest & record = options.Record;
  record.Program = "polyp-cad";
  record.Version = POLYP_CAD_VERSION;
  record.Command = kind;
  record.Arguments.push_back(cli.GetCommand());
  record.Arguments.insert(record.Arguments.end(), cli.GetArguments().begin(), cli.GetArguments().end());
  record.Input = input.empty() ? std::string() : CanonicalPath(input);
  if (image != nullptr)
  {
    const auto scan = itk::LinesOfCurvature::ScanIdentityOf(image->GetMetaDataDictionary());
    record.SeriesInstanceUID = scan.SeriesInstanceUID;
    record.StudyInstanceUID = scan.StudyInstanceUID;
  }
  return options;
}

} // namespace polypcad

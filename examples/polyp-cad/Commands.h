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
#ifndef PolypCadCommands_h
#define PolypCadCommands_h

#include "CommandLine.h"
#include "itkCTVolumeChecks.h"
#include "itkCTVolumeReader.h"
#include "itkCurvatureLineTracer.h"
#include "itkOptionNames.h"
#include "itkOutputFolderPolicy.h"

#include <iostream>
#include <string>
#include <vector>

namespace polypcad {

/** A sub-command: its arguments (after its name) in, the process exit status out. Errors are thrown:
 * UsageError (exit 2) or any std::exception / itk::ExceptionObject (exit 1). */
using CommandFunction = int (*)(const std::vector<std::string> & arguments);

struct CommandEntry
{
  const char *    Name;
  CommandFunction Run;
  const char *    Summary;
};

/** The table of sub-commands (main.cxx). */
const std::vector<CommandEntry> &
Commands();

int
RunCurvature(const std::vector<std::string> & arguments);
int
RunPhantom(const std::vector<std::string> & arguments);
int
RunStreamlines(const std::vector<std::string> & arguments);
int
RunCandidates(const std::vector<std::string> & arguments);
int
RunDetect(const std::vector<std::string> & arguments);
int
RunStudy(const std::vector<std::string> & arguments);
int
RunRender(const std::vector<std::string> & arguments);
int
RunCompare(const std::vector<std::string> & arguments);
int
RunSrRead(const std::vector<std::string> & arguments);

/** Declares --image IMG, --dicom DIR and --series UID on a command. */
void
AddVolumeOptions(CommandLine & cli);
/** Declares --max-memory SIZE (AddVolumeOptions does too); ApplyMemoryOption sets the process's memory
 * budget from it (itkMemoryBudget.h), throwing UsageError on a bad size. */
void
AddMemoryOption(CommandLine & cli);
void
ApplyMemoryOption(const CommandLine & cli);
/** Declares --termination paper|closure (how a line of curvature treats its own earlier points); the reader
 * gives the choice. */
void
AddTerminationOption(CommandLine & cli);
itk::LinesOfCurvature::TerminationRule
ReadTerminationOption(const CommandLine & cli);

/** The value of a choice option by its name (the names and their meaning are the library's, shared with the
 * Python package: itkOptionNames.h, itkPolypCadApplication.h); an unknown name is a usage error. */
template <typename TEnum>
TEnum
GetNamed(const CommandLine &                                           cli,
         const std::string &                                           option,
         const std::vector<itk::LinesOfCurvature::NamedValue<TEnum>> & names)
{
  return itk::LinesOfCurvature::ValueOfName(
    names, cli.GetChoice(option, itk::LinesOfCurvature::ChoiceNames(names)), "--" + option);
}
/** The one-line warning of a volume with dense voxels (metal, saturated data) and the candidates dropped on them. */
std::string
DenseMaterialWarning(const std::string &                                command,
                     const itk::LinesOfCurvature::CTVolumeCheckResult & input,
                     double                                             ceiling,
                     std::size_t                                        dropped);
/** Reads the volume named by --image or --dicom (exactly one of them); the reader's decisions go to `log`
 * (standard error by default). */
itk::LinesOfCurvature::CTImageType::Pointer
ReadVolume(const CommandLine & cli, std::ostream * log = &std::cerr);

/** Declares --force on a command that writes (the output policy, itkOutputFolderPolicy.h). */
void
AddForceOption(CommandLine & cli, const std::string & help);
/** The checks on a run's outputs, made before it reads anything: the single files of `fileOptions` that are
 * given and the result folder of `folderOption` (if any).  An output that is, contains or lies inside one
 * of the run's inputs (--image, --dicom, --cohort, --points, --centers, --truth, --model), or overlaps
 * another output, is a UsageError.  A file: CheckOutputFile (an existing one only with --force; without,
 * its commit will not replace a file that appears meanwhile), and its stale temporaries removed with a
 * note.  The folder: CheckOutputFolder with --force (the input's identity is compared once the input is
 * read: ResultFolderOptions). */
void
CheckOutputs(const CommandLine &              cli,
             const std::vector<std::string> & fileOptions,
             const std::string &              folderOption = "");
/** The AtomicOutputFolder options of a result folder: --force, notes on standard error, and the manifest
 * record: program and version, `kind` (the result's command), the command line, the canonical `input`
 * (empty: none) and, from `image`, the DICOM series and study instance UIDs (empty for other files). */
itk::LinesOfCurvature::OutputFolderOptions
ResultFolderOptions(const CommandLine &                        cli,
                    const std::string &                        kind,
                    const std::string &                        input,
                    const itk::LinesOfCurvature::CTImageType * image = nullptr);
} // namespace polypcad

#endif

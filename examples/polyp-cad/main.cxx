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
// polyp-cad: computer-aided detection of colonic polyps in CT colonography with lines of curvature.
#include "Commands.h"
#include "Interrupt.h"
#include "itkMacro.h"

#include <iostream>

namespace polypcad {
const std::vector<CommandEntry> &
Commands()
{
  static const std::vector<CommandEntry> table = {
    { "curvature", RunCurvature, "principal curvatures and directions of the iso-surface at given points" },
    { "streamlines", RunStreamlines, "lines of curvature on the iso-surface in a patch (VTK .vtp, CSV, JSON summary)" },
    { "phantom", RunPhantom, "a synthetic CT colonography scan with known polyps (DICOM or NRRD) and its truth" },
    { "candidates", RunCandidates, "colon lumen and polyp candidates by shape index and curvedness (CSV)" },
    { "detect", RunDetect, "the whole CAD on one scan: candidates, lines of curvature, features, scores, marks" },
    { "study", RunStudy, "the paper's 6.1 evaluation and FROC over a cohort of scans with ground truth" },
    { "render", RunRender, "an off-screen rendering of a patch: shaded wall, lines of curvature as tubes (PNG)" },
    { "compare", RunCompare, "paper Table 1: lines of curvature per patch, triangle mesh (NVV) vs iso-surface" },
    { "sr-read", RunSrRead, "the findings of a DICOM structured report (Colon CAD SR, TID 1500) as JSON" },
  };
  return table;
}
} // namespace polypcad

namespace {
void
PrintOverview(std::ostream & out)
{
  out << "usage: polyp-cad COMMAND [options]   (polyp-cad COMMAND --help for its options; polyp-cad --version)\n\n"
         "commands:\n";
  for (const auto & c : polypcad::Commands())
  {
    std::string name = std::string("  ") + c.Name;
    name.resize(16, ' ');
    out << name << c.Summary << "\n";
  }
}
} // namespace

int
main(int argc, char * argv[])
{
  polypcad::InstallInterruptHandler(); // before any thread starts
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help")
  {
    PrintOverview(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  if (std::string(argv[1]) == "--version")
  {
    // The version every result folder's manifest records (workflows write it into their provenance).
    std::cout << "polyp-cad " << POLYP_CAD_VERSION << "\n";
    return 0;
  }
  const std::string        command = argv[1];
  std::vector<std::string> arguments(argv + 2, argv + argc);
  for (const auto & c : polypcad::Commands())
  {
    if (command != c.Name)
    {
      continue;
    }
    try
    {
      return c.Run(arguments);
    }
    catch (const polypcad::UsageError & e)
    {
      std::cerr << "polyp-cad " << command << ": " << e.what() << " (see polyp-cad " << command << " --help)"
                << std::endl;
      return 2;
    }
    catch (const itk::ExceptionObject & e)
    {
      std::cerr << "polyp-cad " << command << ": error: " << polypcad::OneLineMessage(e.GetDescription()) << std::endl;
      return 1;
    }
    catch (const std::exception & e)
    {
      std::cerr << "polyp-cad " << command << ": error: " << polypcad::OneLineMessage(e.what()) << std::endl;
      return 1;
    }
  }
  std::cerr << "polyp-cad: unknown command '" << command << "'\n";
  PrintOverview(std::cerr);
  return 2;
}

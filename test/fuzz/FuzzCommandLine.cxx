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
// libFuzzer harness: the polyp-cad option parser (CommandLine).  The input is split at newlines into
// arguments; the options are those of a real command (--image/--dicom/--series) and one of every kind the
// commands use.  A mistake must be a UsageError; nothing else may escape.
#include "CommandLine.h"
#include "Commands.h"

#include <cstdint>
#include <string>
#include <vector>

namespace {
template <typename TCall>
void
Try(TCall && call)
{
  try
  {
    call();
  }
  catch (const polypcad::UsageError &)
  {}
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  std::vector<std::string> arguments(1);
  for (std::size_t n = 0; n < size; ++n)
  {
    if (data[n] == '\n')
    {
      arguments.emplace_back();
    }
    else
    {
      arguments.back() += static_cast<char>(data[n]);
    }
  }
  polypcad::CommandLine cli("fuzz", "the option parser under fuzzing");
  polypcad::AddVolumeOptions(cli);
  cli.AddOption("sigma", "MM", "a bounded number", "2.0");
  cli.AddOption("iso", "HU", "an unbounded number");
  cli.AddOption("threads", "N", "a bounded whole number");
  cli.AddOption("center", "X,Y,Z", "three numbers");
  cli.AddOption("interpolation", "linear|cubic", "a choice", "linear");
  cli.AddFlag("quiet", "a flag");
  bool parsed = false;
  Try([&] { parsed = cli.Parse(arguments); });
  if (!parsed)
  {
    return 0;
  }
  for (const char * name : { "image", "dicom", "series", "sigma", "iso", "threads", "center", "quiet", "unknown" })
  {
    Try([&] {
      if (cli.Has(name))
      {
        cli.Require(name);
      }
      cli.Get(name);
    });
  }
  Try([&] { cli.GetDouble("sigma", 0.1, 20.0); });
  Try([&] { cli.GetDouble("iso"); });
  Try([&] { cli.GetInteger("threads", 1, 256); });
  Try([&] { cli.GetTriple("center"); });
  Try([&] { cli.GetChoice("interpolation", { "linear", "cubic" }); });
  (void)cli.Usage();
  return 0;
}

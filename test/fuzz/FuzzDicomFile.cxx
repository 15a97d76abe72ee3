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
// libFuzzer harness: one file handed to the DICOM series reader (ReadCTVolume on a folder).  The bytes are
// written as the only file of a private temporary folder; the reader must read it or refuse it with an
// itk::ExceptionObject (a one-line message), within the memory budget.
#include "itkCTVolumeReader.h"
#include "itkMacro.h"
#include "itkMemoryBudget.h"
#include "itkMultiThreaderBase.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace {
void
RemoveFolder();

/** The harness's private folder, made on first use and removed at exit (never destroyed before that). */
const std::string &
Folder()
{
  static const std::string * folder = [] {
    char pattern[] = "/tmp/loc-fuzz-dicom-XXXXXX";
    if (::mkdtemp(pattern) == nullptr)
    {
      std::abort();
    }
    // A fuzzed header may declare a huge image: the reader must refuse it by the budget, not allocate it.
    itk::LinesOfCurvature::SetMemoryBudget(256u << 20);
    // One thread: the coverage of an input does not depend on how the resampling filters' threads are
    // scheduled (runs of one seed still drift apart a little; see README, Fuzzing).
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
    // The reader's watchdog stops a child GDCM is stuck in after 3 s (60 s by default), within
    // libFuzzer's 10 s per input: a file GDCM loops on is refused, as the reader does in use.
    ::setenv("LOC_ISOLATION_IDLE_SECONDS", "3", 1);
    auto * name = new std::string(pattern);
    std::atexit(RemoveFolder);
    return name;
  }();
  return *folder;
}

void
RemoveFolder()
{
  std::remove((Folder() + "/slice.dcm").c_str());
  ::rmdir(Folder().c_str());
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string file = Folder() + "/slice.dcm";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
  }
  std::ostringstream                   log;
  itk::LinesOfCurvature::CTReadOptions options;
  options.Log = &log;
  options.HoldCodecNotes = false; // a crash report must reach standard error as it is written
  try
  {
    const auto image = itk::LinesOfCurvature::ReadCTVolume(Folder(), options);
    (void)image;
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string message = e.GetDescription();
    if (message.empty())
    {
      std::abort(); // a refusal says why
    }
  }
  return 0;
}

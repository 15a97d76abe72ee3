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
// Real-world odd DICOM files (Debian's python3-pydicom test files: truncated, big-endian, compressed,
// missing meta, bad VR, non-image objects, DICOMDIRs, ...) handed to the series reader:
//   itkDicomCorpusTest CORPUS_DIR WORK_DIR
// Every regular file under CORPUS_DIR is read (a) alone in a folder and (b) mixed into a small phantom CT
// series.  (a) must give a volume or a one-line refusal; (b) must read the phantom series unchanged (the
// odd file is another series, or not DICOM, and is ignored) or refuse with a one-line message.  Nothing
// may crash.  Prints one line per file and a summary; exit status 1 when any check fails.
#include "itkCTVolumeReader.h"
#include "itkDicomSeriesWriter.h"
#include "itkMacro.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using itk::LinesOfCurvature::CTImageType;

/** "read NXxNYxNZ" or "refused: <message>"; ok is false when a refusal is not one non-empty line. */
std::string
TryRead(const std::string & folder, CTImageType::Pointer & image, bool & ok)
{
  std::ostringstream                   log;
  itk::LinesOfCurvature::CTReadOptions options;
  options.Log = &log;
  try
  {
    image = itk::LinesOfCurvature::ReadCTVolume(folder, options);
    const auto size = image->GetLargestPossibleRegion().GetSize();
    ok = true;
    return "read " + std::to_string(size[0]) + "x" + std::to_string(size[1]) + "x" + std::to_string(size[2]);
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string message = e.GetDescription();
    ok = !message.empty() && message.find('\n') == std::string::npos;
    image = nullptr;
    return "refused: " + message;
  }
}
} // namespace

int
main(int argc, char * argv[])
{
  if (argc != 3)
  {
    std::cerr << "usage: itkDicomCorpusTest CORPUS_DIR WORK_DIR" << std::endl;
    return 2;
  }
  const fs::path  corpus = argv[1], work = argv[2];
  std::error_code error;
  fs::remove_all(work, error);
  fs::create_directories(work);

  // The phantom series: a small CT volume with a known pattern.
  auto                  phantom = CTImageType::New();
  CTImageType::SizeType size = { { 24, 20, 6 } };
  phantom->SetRegions(size);
  phantom->Allocate();
  float * v = phantom->GetBufferPointer();
  for (std::size_t n = 0; n < phantom->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    v[n] = static_cast<float>(static_cast<int>(n % 113) * 9 - 1000);
  }
  const fs::path series = work / "phantom";
  itk::LinesOfCurvature::WriteCTDicomSeries(phantom, series.string());

  std::vector<fs::path> files;
  for (const auto & entry : fs::recursive_directory_iterator(corpus))
  {
    if (entry.is_regular_file())
    {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  std::size_t failures = 0, readAlone = 0, refusedAlone = 0, mixedRead = 0, mixedRefused = 0;
  for (const auto & file : files)
  {
    const std::string name = fs::relative(file, corpus).string();
    // (a) alone.
    const fs::path alone = work / "alone";
    fs::remove_all(alone, error);
    fs::create_directory(alone);
    fs::copy_file(file, alone / file.filename());
    CTImageType::Pointer image;
    bool                 ok = false;
    const std::string    a = TryRead(alone.string(), image, ok);
    (image ? readAlone : refusedAlone) += 1;
    failures += ok ? 0 : 1;
    // (b) mixed into the phantom series.
    const fs::path mixed = work / "mixed";
    fs::remove_all(mixed, error);
    fs::copy(series, mixed);
    fs::copy_file(file, mixed / ("zz-" + file.filename().string()));
    bool              okMixed = false;
    const std::string b = TryRead(mixed.string(), image, okMixed);
    if (image)
    {
      // The phantom series, unchanged.
      bool same = image->GetLargestPossibleRegion().GetSize() == size;
      for (std::size_t n = 0; same && n < phantom->GetBufferedRegion().GetNumberOfPixels(); ++n)
      {
        same = image->GetBufferPointer()[n] == v[n];
      }
      okMixed = okMixed && same;
      ++mixedRead;
    }
    else
    {
      ++mixedRefused;
    }
    failures += okMixed ? 0 : 1;
    std::cout << (ok && okMixed ? "ok   " : "FAIL ") << name << ": alone " << a << "; mixed " << b << std::endl;
  }
  std::cout << files.size() << " files: alone " << readAlone << " read, " << refusedAlone
            << " refused; mixed into the phantom series " << mixedRead << " read the series, " << mixedRefused
            << " refused; " << failures << " failure(s)" << std::endl;
  fs::remove_all(work, error);
  return files.empty() || failures > 0 ? 1 : 0;
}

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
// libFuzzer harness: truth.json as the study reads it (ParseJson, then ParseScanTruth).  Bad input is
// refused with an itk::ExceptionObject; text that parses writes back as JSON that parses to the same text.
#include "itkJsonValue.h"
#include "itkMacro.h"
#include "itkPolypStudy.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  using namespace itk::LinesOfCurvature;
  const std::string text(reinterpret_cast<const char *>(data), size);
  JsonValue         json;
  try
  {
    json = ParseJson(text, "truth.json");
  }
  catch (const itk::ExceptionObject &)
  {
    return 0;
  }
  // Writing is the inverse of parsing: the written text parses, and writes again unchanged.
  const std::string written = json.Write(false);
  try
  {
    if (ParseJson(written, "rewritten").Write(false) != written)
    {
      std::abort();
    }
  }
  catch (const itk::ExceptionObject &)
  {
    std::abort();
  }
  try
  {
    const ScanTruth truth = ParseScanTruth(json, "truth.json");
    (void)truth;
  }
  catch (const itk::ExceptionObject &)
  {}
  return 0;
}

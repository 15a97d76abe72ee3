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
// libFuzzer harness: the points CSV of polyp-cad curvature (ParsePointsCsv) and the CSV number parser.
// Bad input must be refused with an itk::ExceptionObject; an accepted file gives finite points only.
#include "itkCsvTable.h"
#include "itkMacro.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size);
  try
  {
    for (const auto & p : itk::LinesOfCurvature::ParsePointsCsv(text, "fuzz.csv"))
    {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      {
        std::abort(); // an accepted point must be finite
      }
    }
  }
  catch (const itk::ExceptionObject &)
  {}
  try
  {
    if (!std::isfinite(itk::LinesOfCurvature::ParseCsvNumber(text, "fuzz")))
    {
      std::abort();
    }
  }
  catch (const itk::ExceptionObject &)
  {}
  return 0;
}

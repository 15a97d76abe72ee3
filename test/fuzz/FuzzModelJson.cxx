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
// libFuzzer harness: the scoring model file (--model MODEL.json: ParseJson, then LogisticModel::FromJson).
// Bad input is refused with an itk::ExceptionObject; an accepted model predicts a probability in [0, 1]
// (never NaN) and writes back as a model that reads again.
#include "itkJsonValue.h"
#include "itkLogisticModel.h"
#include "itkMacro.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  using namespace itk::LinesOfCurvature;
  const std::string text(reinterpret_cast<const char *>(data), size);
  LogisticModel     model;
  try
  {
    model = LogisticModel::FromJson(ParseJson(text, "model.json"), "model.json");
  }
  catch (const itk::ExceptionObject &)
  {
    return 0;
  }
  for (const double x : { 0.0, 1.0, -1.0, 1e3 })
  {
    const double p = model.Predict(std::vector<double>(model.Features.size(), x));
    if (!(p >= 0.0 && p <= 1.0))
    {
      std::abort();
    }
  }
  try
  {
    LogisticModel::FromJson(ParseJson(model.ToJson().Write(), "written"), "written");
  }
  catch (const itk::ExceptionObject &)
  {
    std::abort();
  }
  return 0;
}

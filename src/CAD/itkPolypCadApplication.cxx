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
#include "itkPolypCadApplication.h"

#include "itkJsonValue.h"
#include "itkMetaDataObject.h"

#include <cmath>

namespace itk {
namespace LinesOfCurvature {
inline namespace Cad {

namespace {
/** ValueOfName, its error as a PolypCadSettingError of `setting`. */
template <typename TEnum>
TEnum
Named(const std::vector<NamedValue<TEnum>> & names, const std::string & name, const std::string & setting)
{
  try
  {
    return ValueOfName(names, name, setting);
  }
  catch (const std::invalid_argument & e)
  {
    const std::string what = e.what();
    throw PolypCadSettingError(setting, what.substr(setting.size() + 2)); // without "<setting>: "
  }
}

void
RequireFinite(double value, const std::string & setting, bool positive, bool nonNegative = false)
{
  if (!std::isfinite(value) || (positive && !(value > 0.0)) || (nonNegative && !(value >= 0.0)))
  {
    throw PolypCadSettingError(setting,
                               positive      ? "expected a finite number > 0"
                               : nonNegative ? "expected a finite number >= 0"
                                             : "expected a finite number");
  }
}

LogisticModel
CheckedModel(LogisticModel model, const std::string & source)
{
  for (const auto & term : model.Features)
  {
    if (!IsModelTerm(term))
    {
      throw std::runtime_error(source + ": the model uses an unknown feature '" + term + "'");
    }
  }
  return model;
}
} // namespace

PolypCadSettings
MakePolypCadSettings(const PolypCadRequest & request)
{
  PolypCadSettings     settings;
  PolypCadParameters & parameters = settings.Parameters;
  settings.Request = request;
  parameters.Scoring = Named(ScoringNames(), request.Scoring, "scoring");
  parameters.Interpolation = Named(InterpolationNames(), request.Interpolation, "interpolation");
  parameters.Cleansing = Named(CleansingNames(), request.Cleansing, "cleansing");
  Named(IntegratorNames(), request.Integrator, "integrator");
  Named(TerminationNames(), request.Termination, "termination");
  RequireFinite(request.Sigma, "sigma", true);
  RequireFinite(request.IsoValue, "iso", false);
  RequireFinite(request.HyperbolicTolerance, "hyperbolic-tolerance", false, true);
  RequireFinite(request.ClosureDistance, "closure-distance", true);
  RequireFinite(request.ClosureArcLength, "closure-arc", false, true);
  if (request.MaximumStepsPerHalf < 1)
  {
    throw PolypCadSettingError("max-steps", "expected at least 1");
  }
  parameters.Sigma = request.Sigma;
  parameters.IsoValue = request.IsoValue;
  parameters.HyperbolicTolerance = request.HyperbolicTolerance;
  parameters.Threads = request.Threads;

  const bool thresholdGiven = !std::isnan(request.Threshold);
  if (thresholdGiven && !request.OperatingPoint.empty())
  {
    throw PolypCadSettingError("threshold", "give a threshold or an operating point, not both");
  }
  OperatingPoint point;
  if (thresholdGiven)
  {
    if (!(request.Threshold >= 0.0) || !std::isfinite(request.Threshold))
    {
      throw PolypCadSettingError("threshold", "expected a finite number >= 0");
    }
    point = { OperatingPoint::Kind::Threshold, request.Threshold };
  }
  else if (!request.OperatingPoint.empty())
  {
    try
    {
      point = ParseOperatingPoint(request.OperatingPoint);
    }
    catch (const ExceptionObject & e)
    {
      std::string       message = OneLineErrorMessage(e.GetDescription());
      const std::string subject = "operating point: ";
      if (message.compare(0, subject.size(), subject) == 0)
      {
        message.erase(0, subject.size());
      }
      throw PolypCadSettingError("operating-point", message);
    }
  }
  if (point.Type == OperatingPoint::Kind::FalsePositives && parameters.Scoring != ScoringMode::Logistic)
  {
    throw PolypCadSettingError("operating-point",
                               "fp=N needs the logistic model's calibration: the paper's scoring takes threshold=T "
                               "(rad)");
  }

  settings.ModelSource = "built-in";
  if (parameters.Scoring == ScoringMode::Logistic)
  {
    if (!request.ModelFile.empty())
    {
      settings.ModelSource = request.ModelFile;
      parameters.Model =
        CheckedModel(LogisticModel::FromJson(ReadJsonFile(request.ModelFile), request.ModelFile), request.ModelFile);
    }
    else if (!request.ModelText.empty())
    {
      settings.ModelSource = "model";
      parameters.Model = CheckedModel(LogisticModel::FromJson(ParseJson(request.ModelText, "model"), "model"), "model");
    }
    else
    {
      parameters.Model = DefaultPolypModel();
    }
  }
  // The operating point: a threshold given, the model's threshold for a budget of false marks, or the model's own.
  try
  {
    settings.OperatingPoint = ApplyOperatingPoint(parameters, point);
  }
  catch (const ExceptionObject & e)
  {
    throw PolypCadSettingError("operating-point", OneLineErrorMessage(e.GetDescription()));
  }
  return settings;
}

void
ApplyTracerSettings(PolypCadParameters & p, const PolypCadRequest & r, const CTImageType::SpacingType & spacing)
{
  const double diagonal = std::sqrt(spacing[0] * spacing[0] + spacing[1] * spacing[1] + spacing[2] * spacing[2]);
  p.Tracer = CurvatureLineTracerParameters::Defaults(diagonal);
  p.TracerDefaults = false;
  p.Tracer.Integrator = Named(IntegratorNames(), r.Integrator, "integrator");
  p.Tracer.Termination = Named(TerminationNames(), r.Termination, "termination");
  p.Tracer.ClosureDistance = r.ClosureDistance;
  p.Tracer.ClosureArcLength = r.ClosureArcLength;
  p.Tracer.MaximumStepsPerHalf = r.MaximumStepsPerHalf;
}

std::string
OneLineErrorMessage(std::string what)
{
  const std::string prefix = "ITK ERROR: ";
  for (auto at = what.find(prefix); at != std::string::npos; at = what.find(prefix))
  {
    what.erase(at, prefix.size());
  }
  // "ClassName(0x55d0c3a0): " at the start.
  const auto open = what.find("(0x");
  const auto close = what.find("): ");
  if (open != std::string::npos && close != std::string::npos && open < close && what.find(' ') > open)
  {
    what.erase(0, close + 3);
  }
  for (char & c : what)
  {
    c = (c == '\n' || c == '\r') ? ' ' : c;
  }
  while (!what.empty() && what.back() == ' ')
  {
    what.pop_back();
  }
  return what;
}

std::string
DicomAttribute(const MetaDataDictionary & dictionary, const std::string & tag)
{
  std::string value;
  ExposeMetaData<std::string>(dictionary, tag, value);
  const auto last = value.find_last_not_of(" \0", std::string::npos, 2);
  return last == std::string::npos ? std::string() : value.substr(0, last + 1);
}

ScanIdentity
ScanIdentityOf(const MetaDataDictionary & dictionary)
{
  ScanIdentity id;
  id.PatientID = DicomAttribute(dictionary, "0010|0020");
  id.StudyInstanceUID = DicomAttribute(dictionary, "0020|000d");
  id.SeriesInstanceUID = DicomAttribute(dictionary, "0020|000e");
  id.FrameOfReferenceUID = DicomAttribute(dictionary, "0020|0052");
  return id;
}

} // end namespace Cad
} // end namespace LinesOfCurvature
} // end namespace itk

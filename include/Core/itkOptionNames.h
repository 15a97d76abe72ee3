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
#ifndef itkOptionNames_h
#define itkOptionNames_h

#include "itkCurvatureLineTracer.h"
#include "itkIsoSurfaceEvaluator.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Options {

/** One value of a setting chosen by name: on the command line (--integrator rk4) and in Python
 * (integrator="rk4") alike. */
template <typename TEnum>
struct NamedValue
{
  const char * Name;
  TEnum        Value;
};

/** The names of the curvature library's choices, in the order help texts list them (the names themselves are
 * the enums' own, IntegratorTypeName and the like, where the library has them). */
inline const std::vector<NamedValue<InterpolationMode>> &
InterpolationNames()
{
  static const std::vector<NamedValue<InterpolationMode>> names{
    { InterpolationModeName(InterpolationMode::Linear), InterpolationMode::Linear },
    { InterpolationModeName(InterpolationMode::Cubic), InterpolationMode::Cubic }
  };
  return names;
}
inline const std::vector<NamedValue<IntegratorType>> &
IntegratorNames()
{
  static const std::vector<NamedValue<IntegratorType>> names{
    { IntegratorTypeName(IntegratorType::Euler), IntegratorType::Euler },
    { IntegratorTypeName(IntegratorType::RungeKutta2), IntegratorType::RungeKutta2 },
    { IntegratorTypeName(IntegratorType::RungeKutta4), IntegratorType::RungeKutta4 }
  };
  return names;
}
inline const std::vector<NamedValue<TerminationRule>> &
TerminationNames()
{
  static const std::vector<NamedValue<TerminationRule>> names{
    { TerminationRuleName(TerminationRule::Paper), TerminationRule::Paper },
    { TerminationRuleName(TerminationRule::Closure), TerminationRule::Closure }
  };
  return names;
}
inline const std::vector<NamedValue<StreamlineFamilySelection>> &
FamilySelectionNames()
{
  static const std::vector<NamedValue<StreamlineFamilySelection>> names{ { "max", StreamlineFamilySelection::Maximum },
                                                                         { "min", StreamlineFamilySelection::Minimum },
                                                                         { "both", StreamlineFamilySelection::Both } };
  return names;
}
inline const std::vector<NamedValue<StreamlineFamily>> &
FamilyNames()
{
  static const std::vector<NamedValue<StreamlineFamily>> names{ { "max", StreamlineFamily::Maximum },
                                                                { "min", StreamlineFamily::Minimum } };
  return names;
}
inline const std::vector<NamedValue<SeedingMode>> &
SeedingNames()
{
  static const std::vector<NamedValue<SeedingMode>> names{ { "curvature", SeedingMode::CurvatureControlled },
                                                           { "even", SeedingMode::EvenlySpaced } };
  return names;
}

/** The names alone ("linear", "cubic"), for a command line's list of choices. */
template <typename TEnum>
std::vector<std::string>
ChoiceNames(const std::vector<NamedValue<TEnum>> & names)
{
  std::vector<std::string> out;
  for (const auto & n : names)
  {
    out.emplace_back(n.Name);
  }
  return out;
}

/** The value named `name`; throws std::invalid_argument "<setting>: expected a|b, got 'x'" for any other name. */
template <typename TEnum>
TEnum
ValueOfName(const std::vector<NamedValue<TEnum>> & names, const std::string & name, const std::string & setting)
{
  std::string list;
  for (const auto & n : names)
  {
    if (name == n.Name)
    {
      return n.Value;
    }
    list += (list.empty() ? "" : "|") + std::string(n.Name);
  }
  throw std::invalid_argument(setting + ": expected " + list + ", got '" + name + "'");
}

} // end namespace Options
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

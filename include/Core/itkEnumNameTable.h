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
#ifndef itkEnumNameTable_h
#define itkEnumNameTable_h

#include <cstddef>
#include <string>

namespace itk {
namespace LinesOfCurvature {

/** One enumerator and the name it is written with (in CSV and JSON files, reports, options and messages).
 *
 * Every enumeration the module writes by name keeps one table of these, a constant array beside the
 * function that names it: the table serves both directions (enumerator to name, name to enumerator) and
 * the list of valid names in an error message, so that the three cannot drift apart. */
template <typename TEnum>
struct NamedEnumerator
{
  TEnum        Value;
  const char * Name;
};

/** The name of `value` in `table`, or `fallback` when the table does not hold it. */
template <typename TEnum, std::size_t N>
constexpr const char *
NameInTable(const NamedEnumerator<TEnum> (&table)[N], TEnum value, const char * fallback = "unknown")
{
  for (const auto & entry : table)
  {
    if (entry.Value == value)
    {
      return entry.Name;
    }
  }
  return fallback;
}

/** Sets `value` to the enumerator called `name` in `table`; false (and `value` untouched) when none is. */
template <typename TEnum, std::size_t N>
bool
EnumeratorInTable(const NamedEnumerator<TEnum> (&table)[N], const std::string & name, TEnum & value)
{
  for (const auto & entry : table)
  {
    if (name == entry.Name)
    {
      value = entry.Value;
      return true;
    }
  }
  return false;
}

/** The table's names for a message: "a, b or c". */
template <typename TEnum, std::size_t N>
std::string
NamesInTable(const NamedEnumerator<TEnum> (&table)[N])
{
  std::string names;
  for (std::size_t i = 0; i < N; ++i)
  {
    names += (i == 0 ? "" : (i + 1 == N ? " or " : ", "));
    names += table[i].Name;
  }
  return names;
}

} // end namespace LinesOfCurvature
} // end namespace itk

#endif

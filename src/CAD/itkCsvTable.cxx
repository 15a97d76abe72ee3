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
#include "itkCsvTable.h"
#include "itkMacro.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

namespace {
std::vector<std::string>
SplitFields(const std::string & line)
{
  std::vector<std::string> fields;
  std::string              field;
  std::istringstream       in(line);
  while (std::getline(in, field, ','))
  {
    const auto first = field.find_first_not_of(" \t\r");
    const auto last = field.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? std::string() : field.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',')
  {
    fields.emplace_back();
  }
  return fields;
}
} // namespace

std::vector<std::array<double, 3>>
ParsePointsCsv(const std::string & text, const std::string & sourceName)
{
  std::istringstream                 in(text);
  std::string                        line;
  std::vector<std::array<double, 3>> points;
  int                                column[3] = { -1, -1, -1 };
  bool                               haveHeader = false;
  std::size_t                        lineNumber = 0;
  while (std::getline(in, line))
  {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#')
    {
      continue;
    }
    const auto fields = SplitFields(line);
    if (!haveHeader)
    {
      for (std::size_t f = 0; f < fields.size(); ++f)
      {
        for (int a = 0; a < 3; ++a)
        {
          if (fields[f] == std::string(1, "xyz"[a]))
          {
            column[a] = static_cast<int>(f);
          }
        }
      }
      for (int a = 0; a < 3; ++a)
      {
        if (column[a] < 0)
        {
          itkGenericExceptionMacro(<< sourceName << ":" << lineNumber
                                   << ": the header must name the columns x,y,z (got \"" << line << "\")");
        }
      }
      haveHeader = true;
      continue;
    }
    std::array<double, 3> p{};
    for (int a = 0; a < 3; ++a)
    {
      if (static_cast<std::size_t>(column[a]) >= fields.size() || fields[column[a]].empty())
      {
        itkGenericExceptionMacro(<< sourceName << ":" << lineNumber << ": missing value for "
                                 << "xyz"[a]);
      }
      const std::string & s = fields[column[a]];
      char *              end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      {
        itkGenericExceptionMacro(<< sourceName << ":" << lineNumber << ": \"" << s
                                 << "\" is not a finite number (column "
                                 << "xyz"[a] << ")");
      }
      p[a] = v;
    }
    points.push_back(p);
  }
  if (!haveHeader)
  {
    itkGenericExceptionMacro(<< sourceName << ": empty points file (expected a header x,y,z)");
  }
  return points;
}

std::vector<std::array<double, 3>>
ReadPointsCsv(const std::string & fileName)
{
  std::ifstream in(fileName, std::ios::binary);
  if (!in)
  {
    itkGenericExceptionMacro(<< fileName << ": cannot open points file (" << std::strerror(errno) << ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParsePointsCsv(text.str(), fileName);
}

std::size_t
CsvTable::Column(const std::string & name, const std::string & source) const
{
  for (std::size_t c = 0; c < Columns.size(); ++c)
  {
    if (Columns[c] == name)
    {
      return c;
    }
  }
  itkGenericExceptionMacro(<< source << ": no column '" << name << "'");
}

CsvTable
ParseCsvTable(const std::string & text, const std::string & sourceName)
{
  std::istringstream in(text);
  CsvTable           table;
  std::string        line;
  std::size_t        lineNumber = 0;
  while (std::getline(in, line))
  {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (line.empty())
    {
      continue;
    }
    auto fields = SplitFields(line);
    if (table.Columns.empty())
    {
      table.Columns = std::move(fields);
      continue;
    }
    if (fields.size() != table.Columns.size())
    {
      itkGenericExceptionMacro(<< sourceName << ":" << lineNumber << ": " << fields.size() << " fields, the header has "
                               << table.Columns.size());
    }
    table.Rows.push_back(std::move(fields));
    table.Lines.push_back(lineNumber);
  }
  if (table.Columns.empty())
  {
    itkGenericExceptionMacro(<< sourceName << ": empty file (expected a header line)");
  }
  return table;
}

CsvTable
ReadCsvTable(const std::string & fileName)
{
  std::ifstream in(fileName, std::ios::binary);
  if (!in)
  {
    itkGenericExceptionMacro(<< fileName << ": cannot open (" << std::strerror(errno) << ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsvTable(text.str(), fileName);
}

double
ParseCsvNumber(const std::string & field, const std::string & context)
{
  char * end = nullptr;
  errno = 0;
  const double v = std::strtod(field.c_str(), &end);
  if (field.empty() || end == field.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
  {
    itkGenericExceptionMacro(<< context << ": \"" << field << "\" is not a finite number");
  }
  return v;
}

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

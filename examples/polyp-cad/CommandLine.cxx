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
#include "CommandLine.h"
#include "itkPolypCadApplication.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace polypcad {

CommandLine::CommandLine(std::string command, std::string summary)
    : m_Command(std::move(command))
    , m_Summary(std::move(summary))
{
  AddFlag("help", "print this help and exit");
}

void
CommandLine::AddOption(const std::string & name,
                       const std::string & valueName,
                       const std::string & help,
                       const std::string & defaultValue)
{
  m_Order.push_back(name);
  m_Options[name] = Option{ valueName.empty() ? std::string("VALUE") : valueName, help, defaultValue };
}

void
CommandLine::AddFlag(const std::string & name, const std::string & help)
{
  m_Order.push_back(name);
  m_Options[name] = Option{ std::string(), help, std::string() };
}

bool
CommandLine::Parse(const std::vector<std::string> & arguments)
{
  m_Arguments = arguments;
  for (std::size_t i = 0; i < arguments.size(); ++i)
  {
    std::string a = arguments[i];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0)
    {
      throw UsageError("unexpected argument '" + a + "' (options start with --)");
    }
    std::string name = a.substr(2);
    std::string value;
    bool        inlineValue = false;
    const auto  eq = name.find('=');
    if (eq != std::string::npos)
    {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inlineValue = true;
    }
    const auto option = m_Options.find(name);
    if (option == m_Options.end())
    {
      throw UsageError("unknown option --" + name);
    }
    if (m_Values.count(name))
    {
      throw UsageError("option --" + name + " given twice");
    }
    if (option->second.ValueName.empty())
    {
      if (inlineValue)
      {
        throw UsageError("option --" + name + " takes no value");
      }
      m_Values[name] = "1";
      continue;
    }
    if (!inlineValue)
    {
      if (i + 1 >= arguments.size())
      {
        throw UsageError("option --" + name + " needs a value (" + option->second.ValueName + ")");
      }
      value = arguments[++i];
    }
    m_Values[name] = value;
  }
  return !m_Values.count("help");
}

bool
CommandLine::Has(const std::string & name) const
{
  if (m_Values.count(name))
  {
    return true;
  }
  const auto option = m_Options.find(name);
  return option != m_Options.end() && !option->second.Default.empty();
}

std::string
CommandLine::Get(const std::string & name) const
{
  const auto v = m_Values.find(name);
  if (v != m_Values.end())
  {
    return v->second;
  }
  const auto option = m_Options.find(name);
  return option == m_Options.end() ? std::string() : option->second.Default;
}

std::string
CommandLine::Require(const std::string & name) const
{
  if (!Has(name) || Get(name).empty())
  {
    throw UsageError("missing required option --" + name);
  }
  return Get(name);
}

namespace {
double
ParseNumber(const std::string & option, const std::string & text)
{
  char * end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
  {
    throw UsageError("--" + option + ": expected a number, got '" + text + "'");
  }
  return v;
}
} // namespace

double
CommandLine::GetDouble(const std::string & name, double minimum, double maximum) const
{
  const double v = ParseNumber(name, Require(name));
  if (v < minimum || v > maximum)
  {
    std::ostringstream message;
    message << "--" << name << ": " << v << " is out of range [" << minimum << ", " << maximum << "]";
    throw UsageError(message.str());
  }
  return v;
}

long
CommandLine::GetInteger(const std::string & name, long minimum, long maximum) const
{
  const std::string text = Require(name);
  char *            end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE)
  {
    throw UsageError("--" + name + ": expected a whole number, got '" + text + "'");
  }
  if (v < minimum || v > maximum)
  {
    std::ostringstream message;
    message << "--" << name << ": " << v << " is out of range [" << minimum << ", " << maximum << "]";
    throw UsageError(message.str());
  }
  return v;
}

std::array<double, 3>
CommandLine::GetTriple(const std::string & name) const
{
  const std::string        text = Require(name);
  std::vector<std::string> parts;
  std::string              part;
  std::istringstream       in(text);
  while (std::getline(in, part, ','))
  {
    parts.push_back(part);
  }
  if (parts.size() != 3 || text.back() == ',')
  {
    throw UsageError("--" + name + ": expected three comma-separated numbers (x,y,z), got '" + text + "'");
  }
  return { { ParseNumber(name, parts[0]), ParseNumber(name, parts[1]), ParseNumber(name, parts[2]) } };
}

std::string
CommandLine::GetChoice(const std::string & name, const std::vector<std::string> & allowed) const
{
  const std::string v = Require(name);
  std::string       list;
  for (const auto & a : allowed)
  {
    if (a == v)
    {
      return v;
    }
    list += (list.empty() ? "" : "|") + a;
  }
  throw UsageError("--" + name + ": expected one of " + list + ", got '" + v + "'");
}

std::string
CommandLine::Usage() const
{
  std::ostringstream out;
  out << "usage: polyp-cad " << m_Command << " [options]\n" << m_Summary << "\n\noptions:\n";
  for (const auto & name : m_Order)
  {
    const Option & o = m_Options.at(name);
    std::string    left = "  --" + name + (o.ValueName.empty() ? "" : " " + o.ValueName);
    if (left.size() < 30)
    {
      left.resize(30, ' ');
    }
    else
    {
      left += "\n" + std::string(30, ' ');
    }
    out << left << o.Help;
    if (!o.Default.empty())
    {
      out << " (default " << o.Default << ")";
    }
    out << "\n";
  }
  return out.str();
}

/** An exception's text as one plain line: without ITK's "ITK ERROR: " and "Class(0x...): " prefixes and
 * with line breaks folded. */
std::string
OneLineMessage(std::string what)
{
  return itk::LinesOfCurvature::OneLineErrorMessage(std::move(what));
}

} // namespace polypcad

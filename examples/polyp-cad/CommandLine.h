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
#ifndef PolypCadCommandLine_h
#define PolypCadCommandLine_h

#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace polypcad {

/** A mistake in how the program was called: the message is printed with the usage, exit status 2. */
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** The options of one sub-command: `--name value` and `--flag`, each declared before parsing. */
class CommandLine
{
public:
  CommandLine(std::string command, std::string summary);

  /** Declares an option taking a value, shown in the usage as `--name VALUE`; empty default = unset. */
  void
  AddOption(const std::string & name,
            const std::string & valueName,
            const std::string & help,
            const std::string & defaultValue = "");
  /** Declares a flag (no value). */
  void
  AddFlag(const std::string & name, const std::string & help);

  /** Parses the arguments after the sub-command's name; throws UsageError on unknown options, missing
   * values or repeated options. Returns false when --help was given (the usage was requested). */
  bool
  Parse(const std::vector<std::string> & arguments);

  bool
  Has(const std::string & name) const;
  std::string
  Get(const std::string & name) const;
  /** The option's value, required: throws UsageError naming the option when it is absent. */
  std::string
  Require(const std::string & name) const;
  /** A finite number, optionally within [minimum, maximum]; throws UsageError otherwise. */
  double
  GetDouble(const std::string & name, double minimum = -1e300, double maximum = 1e300) const;
  long
  GetInteger(const std::string & name, long minimum, long maximum) const;
  /** Three comma-separated finite numbers, e.g. --center 12.5,-3,40. */
  std::array<double, 3>
  GetTriple(const std::string & name) const;
  /** One of the allowed words. */
  std::string
  GetChoice(const std::string & name, const std::vector<std::string> & allowed) const;

  std::string
  Usage() const;
  const std::string &
  GetCommand() const
  {
    return m_Command;
  }
  /** The arguments Parse() was given (after the sub-command's name). */
  const std::vector<std::string> &
  GetArguments() const
  {
    return m_Arguments;
  }

private:
  struct Option
  {
    std::string ValueName; // empty for a flag
    std::string Help;
    std::string Default;
  };
  std::string                        m_Command;
  std::string                        m_Summary;
  std::vector<std::string>           m_Order;
  std::vector<std::string>           m_Arguments;
  std::map<std::string, Option>      m_Options;
  std::map<std::string, std::string> m_Values;
};

/** An exception's text as one plain line: without ITK's "ITK ERROR: " and "Class(0x...): " prefixes and with line
 * breaks folded. */
std::string
OneLineMessage(std::string what);

} // namespace polypcad

#endif

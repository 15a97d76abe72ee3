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
#include "itkLinesOfCurvatureIO.h"
#include "itkMacro.h"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <shared_mutex>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace itk {
namespace LinesOfCurvature {

namespace {
/** The uncommitted temporaries of this process, for RemoveUncommittedOutputs(). */
struct TemporaryRegistry
{
  std::mutex            Mutex;
  std::set<std::string> Paths;
  std::set<std::string> NewFiles; ///< ExpectNewOutputFile, as absolute lexically normal paths
  bool                  Closed{ false };
};
TemporaryRegistry &
Temporaries()
{
  static TemporaryRegistry * registry = new TemporaryRegistry; // never destroyed: usable until _exit
  return *registry;
}
/** Shared by the OutputWriteScopes alive, taken exclusively (for good) by RemoveUncommittedOutputs. */
std::shared_mutex &
WriteGate()
{
  static auto * gate = new std::shared_mutex; // never destroyed: usable until _exit
  return *gate;
}
std::string
AbsoluteName(const std::string & path)
{
  std::error_code error;
  const auto      absolute = std::filesystem::absolute(path, error);
  return (error ? std::filesystem::path(path) : absolute).lexically_normal().string();
}
void
Register(const std::string & path)
{
  auto &                      r = Temporaries();
  std::lock_guard<std::mutex> lock(r.Mutex);
  r.Paths.insert(path);
}
void
Unregister(const std::string & path)
{
  auto &                      r = Temporaries();
  std::lock_guard<std::mutex> lock(r.Mutex);
  r.Paths.erase(path);
}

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

AtomicFileWriter::AtomicFileWriter(std::string target)
    : m_Target(std::move(target))
{
  static std::atomic<unsigned long> counter{ 0 };
  const auto                        slash = m_Target.find_last_of('/');
  const std::string                 dir = slash == std::string::npos ? std::string() : m_Target.substr(0, slash + 1);
  const std::string                 base = slash == std::string::npos ? m_Target : m_Target.substr(slash + 1);
  std::ostringstream                name;
  name << dir << "." << base << ".tmp." << ::getpid() << "." << counter++;
  m_Temporary = name.str();
  Register(m_Temporary);
}

AtomicFileWriter::~AtomicFileWriter()
{
  if (!m_Committed)
  {
    std::remove(m_Temporary.c_str());
  }
  Unregister(m_Temporary);
}

void
AtomicFileWriter::Commit()
{
  auto &                      registry = Temporaries();
  std::lock_guard<std::mutex> lock(registry.Mutex);
  if (registry.Closed)
  {
    itkGenericExceptionMacro(<< m_Target << ": not written (the program is being stopped)");
  }
  const bool mustBeNew = !registry.NewFiles.empty() && registry.NewFiles.count(AbsoluteName(m_Target));
  int        failure = 0;
  if (mustBeNew)
  {
    if (::renameat2(AT_FDCWD, m_Temporary.c_str(), AT_FDCWD, m_Target.c_str(), RENAME_NOREPLACE) != 0)
    {
      failure = errno;
      if (failure == EINVAL || failure == ENOSYS) // a file system without it: check, then rename
      {
        std::error_code error;
        failure = std::filesystem::exists(std::filesystem::symlink_status(m_Target, error)) ? EEXIST
                  : std::rename(m_Temporary.c_str(), m_Target.c_str()) != 0                 ? errno
                                                                                            : 0;
      }
    }
  }
  else if (std::rename(m_Temporary.c_str(), m_Target.c_str()) != 0)
  {
    failure = errno;
  }
  if (failure != 0)
  {
    std::remove(m_Temporary.c_str());
    m_Committed = true;
    registry.Paths.erase(m_Temporary);
    if (failure == EEXIST)
    {
      itkGenericExceptionMacro(<< m_Target << ": a file of that name appeared while the program ran; not replaced");
    }
    itkGenericExceptionMacro(<< m_Target << ": cannot write (" << std::strerror(failure) << ")");
  }
  m_Committed = true;
  registry.Paths.erase(m_Temporary);
}

AtomicOutputFolder::AtomicOutputFolder(std::string target, OutputFolderOptions options)
    : m_Name(std::move(target))
    , m_Options(std::move(options))
{
  namespace fs = std::filesystem;
  while (m_Name.size() > 1 && m_Name.back() == '/')
  {
    m_Name.pop_back();
  }
  CheckOutputFolder(m_Name, m_Options);
  m_Target = CanonicalPath(m_Name);
  const fs::path path(m_Target);
  // Named as the user named the target where that names the same place (not through a final link).
  RemoveStaleTemporaries(
    fs::path(m_Name).filename() == path.filename() ? m_Name : m_Target, m_Options.Log, m_Options.LogPrefix);
  std::error_code error;
  m_Temporary = (path.parent_path() / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  fs::remove_all(m_Temporary, error);
  Register(m_Temporary);
  if (!fs::create_directory(m_Temporary, error))
  {
    Unregister(m_Temporary);
    itkGenericExceptionMacro(<< m_Name << ": cannot create a folder beside it (" << error.message() << ")");
  }
}

AtomicOutputFolder::~AtomicOutputFolder()
{
  if (!m_Committed)
  {
    std::error_code error;
    std::filesystem::remove_all(m_Temporary, error);
  }
  Unregister(m_Temporary);
}

void
AtomicOutputFolder::Commit()
{
  auto &                      registry = Temporaries();
  std::lock_guard<std::mutex> lock(registry.Mutex);
  if (registry.Closed)
  {
    itkGenericExceptionMacro(<< m_Name << ": not written (the program is being stopped)");
  }
  CommitOutputFolder(m_Temporary, m_Target, m_Name, m_Options);
  m_Committed = true;
  registry.Paths.erase(m_Temporary);
}

OutputWriteScope::OutputWriteScope()
{
  WriteGate().lock_shared();
}

OutputWriteScope::~OutputWriteScope()
{
  WriteGate().unlock_shared();
}

std::size_t
RemoveUncommittedOutputs()
{
  WriteGate().lock(); // waits for the writes in progress; never released: the process is being ended
  auto &                      registry = Temporaries();
  std::lock_guard<std::mutex> lock(registry.Mutex);
  registry.Closed = true;
  std::size_t removed = 0;
  // Longest paths first: a temporary inside another temporary folder goes before its parent.
  // A folder is first renamed: threads still writing into it by name then fail to create files there
  // instead of racing the removal (which would leave a folder that is not empty behind).
  for (auto p = registry.Paths.rbegin(); p != registry.Paths.rend(); ++p)
  {
    namespace fs = std::filesystem;
    std::error_code error;
    std::string     doomed = *p;
    if (fs::is_directory(doomed, error))
    {
      const std::string renamed = doomed + ".removing";
      fs::remove_all(renamed, error);
      fs::rename(doomed, renamed, error);
      if (!error)
      {
        doomed = renamed;
      }
    }
    removed += fs::remove_all(doomed, error) > 0 ? 1 : 0;
  }
  registry.Paths.clear();
  return removed;
}

void
ExpectNewOutputFile(const std::string & fileName)
{
  auto &                      registry = Temporaries();
  std::lock_guard<std::mutex> lock(registry.Mutex);
  registry.NewFiles.insert(AbsoluteName(fileName));
}

void
WriteTextFileAtomically(const std::string & fileName, const std::string & contents)
{
  AtomicFileWriter writer(fileName);
  {
    std::ofstream out(writer.GetTemporaryPath(), std::ios::binary);
    if (!out)
    {
      itkGenericExceptionMacro(<< fileName << ": cannot write (" << std::strerror(errno) << ")");
    }
    out << contents;
    out.flush();
    if (!out)
    {
      itkGenericExceptionMacro(<< fileName << ": write failed");
    }
  }
  writer.Commit();
}

} // end namespace LinesOfCurvature
} // end namespace itk

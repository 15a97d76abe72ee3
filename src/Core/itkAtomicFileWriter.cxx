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
#include "itkAtomicFileWriter.h"
#include "itkMacro.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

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
} // namespace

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

void
RegisterTemporaryOutput(const std::string & path)
{
  Register(path);
}

void
UnregisterTemporaryOutput(const std::string & path)
{
  Unregister(path);
}

void
CommitTemporaryOutput(const std::string & temporary, const std::string & name, const std::function<void()> & commit)
{
  auto &                      registry = Temporaries();
  std::lock_guard<std::mutex> lock(registry.Mutex);
  if (registry.Closed)
  {
    itkGenericExceptionMacro(<< name << ": not written (the program is being stopped)");
  }
  commit();
  registry.Paths.erase(temporary);
}

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

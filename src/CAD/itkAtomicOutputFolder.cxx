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
#include "itkAtomicOutputFolder.h"
#include "itkMacro.h"

#include <filesystem>
#include <string>

#include <unistd.h>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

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
  RegisterTemporaryOutput(m_Temporary);
  if (!fs::create_directory(m_Temporary, error))
  {
    UnregisterTemporaryOutput(m_Temporary);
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
  UnregisterTemporaryOutput(m_Temporary);
}

void
AtomicOutputFolder::Commit()
{
  CommitTemporaryOutput(m_Temporary, m_Name, [this] {
    CommitOutputFolder(m_Temporary, m_Target, m_Name, m_Options);
    m_Committed = true;
  });
}

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

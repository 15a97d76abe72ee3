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
#ifndef itkAtomicOutputFolder_h
#define itkAtomicOutputFolder_h

#include "LinesOfCurvatureCADExport.h"
#include "itkMacro.h"
#include "itkAtomicFileWriter.h"
#include "itkOutputFolderPolicy.h"

#include <string>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

/** \class AtomicOutputFolder
 * \brief An output folder that appears whole or not at all, and never costs a file the program did not
 * write: files are written into a temporary folder beside the target (".<name>.tmp.<pid>"), and Commit()
 * puts them in place.  An absent target is the temporary folder renamed; an existing one is kept and only
 * the entries its manifest lists are replaced (CommitOutputFolder, itkOutputFolderPolicy.h).  The
 * constructor applies the output-folder policy (CheckOutputFolder: a folder holding other files, or the
 * result of another input, is refused unless options.Force) and removes the temporaries of `target` left
 * by processes that are gone (noted on options.Log).  The destructor removes an uncommitted temporary
 * folder (an interrupted or failed run leaves the old result, or nothing). */
class LinesOfCurvatureCAD_EXPORT AtomicOutputFolder
{
public:
  /** Throws itk::ExceptionObject (one line) when the policy refuses the target, the parent folder does
   * not exist or the temporary folder cannot be made. */
  explicit AtomicOutputFolder(std::string target, OutputFolderOptions options = {});
  ~AtomicOutputFolder();
  ITK_DISALLOW_COPY_AND_MOVE(AtomicOutputFolder);

  /** The temporary folder; `name` inside it. */
  const std::string &
  GetTemporaryPath() const
  {
    return m_Temporary;
  }
  std::string
  File(const std::string & name) const
  {
    return m_Temporary + "/" + name;
  }
  /** Puts the result in place (with its manifest unless options.WriteManifest is off); throws when the
   * policy now refuses the target (it changed during the run) or a move fails, leaving it as it was. */
  void
  Commit();

private:
  std::string         m_Name; ///< the target as given, for messages
  std::string         m_Target;
  std::string         m_Temporary;
  OutputFolderOptions m_Options;
  bool                m_Committed{ false };
};

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

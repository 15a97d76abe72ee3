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
#ifndef itkAtomicFileWriter_h
#define itkAtomicFileWriter_h

#include "LinesOfCurvatureExport.h"
#include "itkMacro.h"

#include <cstddef>
#include <functional>
#include <string>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

/** \class AtomicFileWriter
 * \brief Writes a file under a temporary name beside the target and renames it into place on Commit():
 * a reader never sees a half-written file, and a failed or interrupted run leaves the old file (or no
 * file) behind.  The destructor removes an uncommitted temporary. */
class LinesOfCurvature_EXPORT AtomicFileWriter
{
public:
  explicit AtomicFileWriter(std::string target);
  ~AtomicFileWriter();
  ITK_DISALLOW_COPY_AND_MOVE(AtomicFileWriter);

  /** Path of the temporary file to write. */
  const std::string &
  GetTemporaryPath() const
  {
    return m_Temporary;
  }
  const std::string &
  GetTarget() const
  {
    return m_Target;
  }
  /** Renames the temporary onto the target; throws when that fails. */
  void
  Commit();

private:
  std::string m_Target;
  std::string m_Temporary;
  bool        m_Committed{ false };
};

/** \class OutputWriteScope
 * \brief Marks a stretch of writing into a temporary output that must not have the folder removed from
 * under it.  Some writers do not survive that: GDCM (built with assertions, as Debian's is) aborts the
 * process when it cannot open a slice file.  While any scope is alive RemoveUncommittedOutputs() waits;
 * once it has run, constructing a scope blocks for good (the process is being ended).  Scopes may be
 * alive on several threads at once; keep each short (one file or one series). */
class LinesOfCurvature_EXPORT OutputWriteScope
{
public:
  OutputWriteScope();
  ~OutputWriteScope();
  ITK_DISALLOW_COPY_AND_MOVE(OutputWriteScope);
};

/** Removes the temporary file or folder of every AtomicFileWriter and AtomicOutputFolder of this process
 * that is not committed yet, and refuses every later Commit() (it throws): the process is about to stop.
 * Thread-safe; a Commit() in progress on another thread is finished first, so a target is never left
 * half-replaced, and so is every OutputWriteScope alive (later ones block: end the process after this
 * call).  A temporary folder is renamed before it is removed, so that writers still using its name fail
 * at once instead of racing the removal.  For an interrupt handler running on its own thread
 * (polyp-cad: SIGINT, SIGTERM, SIGHUP), not for a signal handler proper.  Returns how many temporaries
 * were removed. */
LinesOfCurvature_EXPORT std::size_t
                        RemoveUncommittedOutputs();

/** Marks `fileName` as a file that must not exist when an AtomicFileWriter commits onto it: the commit then
 * never replaces a file (it fails instead), so a file of that name made during the run (by another run, or
 * a user) is kept.  For single-file outputs that CheckOutputFile found absent. */
LinesOfCurvature_EXPORT void
ExpectNewOutputFile(const std::string & fileName);

/** Writes `contents` to `fileName` through an AtomicFileWriter. */
LinesOfCurvature_EXPORT void
WriteTextFileAtomically(const std::string & fileName, const std::string & contents);

/** The registry of this process's uncommitted temporary outputs, which RemoveUncommittedOutputs() removes.
 * AtomicFileWriter registers its own; other writers of temporary outputs (AtomicOutputFolder) use these. */
LinesOfCurvature_EXPORT void
RegisterTemporaryOutput(const std::string & path);
LinesOfCurvature_EXPORT void
UnregisterTemporaryOutput(const std::string & path);
/** Runs `commit` (which puts `temporary` in place) while RemoveUncommittedOutputs() cannot run, then forgets
 * `temporary`.  Throws "<name>: not written (the program is being stopped)" once RemoveUncommittedOutputs()
 * has run; an exception from `commit` leaves `temporary` registered. */
LinesOfCurvature_EXPORT void
CommitTemporaryOutput(const std::string & temporary, const std::string & name, const std::function<void()> & commit);

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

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
#ifndef itkIsolatedProcess_h
#define itkIsolatedProcess_h

#include "LinesOfCurvatureCADExport.h"
#include "itkMacro.h"

#include <cstddef>
#include <functional>
#include <string>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

/** A block of memory shared with the child processes forked after it is made (an anonymous shared
 * mapping, zero-filled): what a job run by RunIsolated writes there is seen by the caller afterwards.
 * Without process isolation (see IsolationAvailable) it is ordinary memory. */
class LinesOfCurvatureCAD_EXPORT SharedMemoryBlock
{
public:
  /** Throws itk::ExceptionObject when `bytes` cannot be mapped. */
  explicit SharedMemoryBlock(std::size_t bytes);
  ~SharedMemoryBlock();
  ITK_DISALLOW_COPY_AND_MOVE(SharedMemoryBlock);

  void *
  Data() const
  {
    return m_Data;
  }
  std::size_t
  Size() const
  {
    return m_Size;
  }

private:
  void *      m_Data{ nullptr };
  std::size_t m_Size{ 0 };
  bool        m_Mapped{ false };
};

/** How a job run by RunIsolated ended. */
struct IsolatedOutcome
{
  /** The job returned (or threw, see Failed); false when the child process died: killed by a signal
   * (an assertion's abort, a segmentation fault, a sanitizer's report) or exited before the job was done. */
  bool Completed{ false };
  /** The job threw; Message holds what it said. */
  bool Failed{ false };
  /** The signal that ended the child, 0 if none. */
  int Signal{ 0 };
  /** The child made no progress (IsolatedHeartbeat) for the idle time given and was killed. */
  bool TimedOut{ false };
  /** One line: what happened to the child when it did not complete. */
  std::string Message;
};

/** True where jobs run in a child process (POSIX fork) and the environment variable LOC_ISOLATION is not
 * "0"; otherwise RunIsolated runs them in this process. */
LinesOfCurvatureCAD_EXPORT bool
IsolationAvailable();

/** Runs `job` in a child process, so that a library that aborts on bad input (Debian's GDCM 3.0 is built
 * with assertions, and asserts on damaged files) ends the child, not the caller.  The child starts with
 * the default signal dispositions and an empty signal mask, dies with its parent, writes its results
 * only into SharedMemoryBlocks made before the call, and leaves by _exit (no atexit handlers, no flushing
 * of the parent's buffers); its standard error goes to /dev/null (LOC_ISOLATED_STDERR=1 keeps it).  The
 * job must not use threads of a pool made before the fork (ITK's filters run single-threaded in it: the
 * global default number of threads is set to 1 in the child).  Blocks until the child has ended.  With
 * `idleSeconds` > 0 a child whose job has not called IsolatedHeartbeat for that long (a library stuck on
 * a file) is killed: TimedOut.  Where isolation is not available, or fork fails, the job runs in this
 * process (and nothing bounds its time). */
LinesOfCurvatureCAD_EXPORT IsolatedOutcome
RunIsolated(const std::function<void()> & job, double idleSeconds = 0.0);

/** Tells RunIsolated's watchdog, from a job in a child process, that the job is making progress.  Does
 * nothing outside a child. */
LinesOfCurvatureCAD_EXPORT void
IsolatedHeartbeat();

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

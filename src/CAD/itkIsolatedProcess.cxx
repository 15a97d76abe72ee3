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
#include "itkIsolatedProcess.h"

#include "itkMacro.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <thread>

#if defined(__unix__) || defined(__APPLE__)
#  define LOC_HAVE_FORK 1
#  include <fcntl.h>
#  include <sys/mman.h>
#  include <sys/wait.h>
#  include <unistd.h>
#  if defined(__linux__)
#    include <sys/prctl.h>
#  endif
#endif

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

SharedMemoryBlock::SharedMemoryBlock(std::size_t bytes)
    : m_Size(bytes)
{
  const std::size_t length = bytes > 0 ? bytes : 1;
#ifdef LOC_HAVE_FORK
  void * p = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED)
  {
    itkGenericExceptionMacro(<< "cannot map " << bytes << " bytes of shared memory: " << std::strerror(errno));
  }
  m_Data = p;
  m_Mapped = true;
#else
  m_Data = std::calloc(length, 1);
  if (m_Data == nullptr)
  {
    itkGenericExceptionMacro(<< "cannot allocate " << bytes << " bytes");
  }
#endif
}

SharedMemoryBlock::~SharedMemoryBlock()
{
#ifdef LOC_HAVE_FORK
  if (m_Mapped)
  {
    ::munmap(m_Data, m_Size > 0 ? m_Size : 1);
    return;
  }
#endif
  std::free(m_Data);
}

bool
IsolationAvailable()
{
#ifdef LOC_HAVE_FORK
  // LOC_ISOLATION=0 runs the jobs in this process (to follow them in a debugger).
  const char * setting = std::getenv("LOC_ISOLATION");
  return setting == nullptr || std::string(setting) != "0";
#else
  return false;
#endif
}

namespace {
#if defined(__clang__) && __clang_major__ >= 13
// How often the wait loop turns (waitpid interrupted by a fuzzer's timers, the watchdog's polls) depends on
// time, not on the input: it is kept out of the coverage a fuzzer steers by.
#  define LOC_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#  define LOC_NO_COVERAGE
#endif

/** The child's heartbeat counter (in shared memory), set in the child only. */
std::atomic<std::uint64_t> * g_Heartbeat = nullptr;

#ifdef LOC_HAVE_FORK
/** Waits for the child; false (errno set) when it cannot be waited for.  With idleSeconds > 0 the child
 * is killed (SIGKILL) when `beats` has not changed for that long; `killed` tells. */
LOC_NO_COVERAGE bool
WaitForChild(pid_t pid, int & status, const std::atomic<std::uint64_t> & beats, double idleSeconds, bool & killed)
{
  killed = false;
  if (!(idleSeconds > 0.0))
  {
    while (::waitpid(pid, &status, 0) < 0)
    {
      if (errno != EINTR)
      {
        return false;
      }
    }
    return true;
  }
  using Clock = std::chrono::steady_clock;
  std::uint64_t seen = beats.load();
  auto          changed = Clock::now();
  auto          pause = std::chrono::microseconds(200);
  while (true)
  {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid)
    {
      return true;
    }
    if (r < 0 && errno != EINTR)
    {
      return false;
    }
    const std::uint64_t now = beats.load();
    if (now != seen)
    {
      seen = now;
      changed = Clock::now();
    }
    else if (std::chrono::duration<double>(Clock::now() - changed).count() > idleSeconds)
    {
      ::kill(pid, SIGKILL);
      killed = true;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
      {}
      return true;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
}
#endif

/** The job in this process: what it threw becomes Failed / Message. */
IsolatedOutcome
RunHere(const std::function<void()> & job)
{
  IsolatedOutcome outcome;
  outcome.Completed = true;
  try
  {
    job();
  }
  catch (const ExceptionObject & e)
  {
    outcome.Failed = true;
    outcome.Message = e.GetDescription();
  }
  catch (const std::exception & e)
  {
    outcome.Failed = true;
    outcome.Message = e.what();
  }
  return outcome;
}
} // namespace

void
IsolatedHeartbeat()
{
  if (g_Heartbeat != nullptr)
  {
    g_Heartbeat->fetch_add(1);
  }
}

IsolatedOutcome
RunIsolated(const std::function<void()> & job, double idleSeconds)
{
#ifdef LOC_HAVE_FORK
  // The child's verdict: 1 done, 2 threw (with the message after it).
  if (!IsolationAvailable())
  {
    return RunHere(job);
  }
  SharedMemoryBlock verdict(512);
  SharedMemoryBlock heartbeat(sizeof(std::atomic<std::uint64_t>));
  auto *            beats = new (heartbeat.Data()) std::atomic<std::uint64_t>(0);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "a heartbeat shared between processes");
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    return RunHere(job);
  }
  if (pid == 0)
  {
#  if defined(__linux__)
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
#  endif
    // Default dispositions: an abort or a fault ends this child, and no handler of the parent (a fuzzer's
    // crash report, polyp-cad's interrupt thread, which does not exist here) runs in it.
    for (const int s : { SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGINT, SIGTERM, SIGHUP, SIGPIPE })
    {
      std::signal(s, SIG_DFL);
    }
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
    // What a library prints as it dies (GDCM's assertion text) is not the caller's message: the caller
    // reports the outcome in its own words.  LOC_ISOLATED_STDERR=1 keeps the child's standard error.
    const char * keep = std::getenv("LOC_ISOLATED_STDERR");
    if (keep == nullptr || std::string(keep) != "1")
    {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0)
      {
        ::dup2(null, 2);
        ::close(null);
      }
    }
    g_Heartbeat = beats;
    auto *                v = static_cast<char *>(verdict.Data());
    const IsolatedOutcome here = RunHere(job);
    if (here.Failed)
    {
      std::strncpy(v + 1, here.Message.c_str(), verdict.Size() - 2);
      v[0] = 2;
    }
    else
    {
      v[0] = 1;
    }
    ::_exit(0);
  }
  int  status = 0;
  bool killed = false;
  if (!WaitForChild(pid, status, *beats, idleSeconds, killed))
  {
    IsolatedOutcome lost;
    lost.Message = std::string("the child process was lost: ") + std::strerror(errno);
    return lost;
  }
  IsolatedOutcome outcome;
  if (killed)
  {
    outcome.TimedOut = true;
    outcome.Signal = SIGKILL;
    outcome.Message = "stopped after " + std::to_string(static_cast<long>(idleSeconds)) + " s without progress";
    return outcome;
  }
  const auto * v = static_cast<const char *>(verdict.Data());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && (v[0] == 1 || v[0] == 2))
  {
    outcome.Completed = true;
    outcome.Failed = v[0] == 2;
    if (outcome.Failed)
    {
      outcome.Message.assign(v + 1, strnlen(v + 1, verdict.Size() - 2));
    }
    return outcome;
  }
  if (WIFSIGNALED(status))
  {
    outcome.Signal = WTERMSIG(status);
    outcome.Message = std::string("ended by signal ") + std::to_string(outcome.Signal) + " (" +
                      (strsignal(outcome.Signal) ? strsignal(outcome.Signal) : "unknown") + ")";
  }
  else
  {
    outcome.Message =
      "exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + " before the job was done";
  }
  return outcome;
#else
  return RunHere(job);
#endif
}

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

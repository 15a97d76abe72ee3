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
#include "Interrupt.h"
#include "itkAtomicFileWriter.h"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include <pthread.h>
#include <unistd.h>

namespace polypcad {

void
InstallInterruptHandler()
{
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  if (pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0)
  {
    return; // the default dispositions stay: outputs are still atomic, only the temporaries may remain
  }
  std::thread([signals] {
    int number = 0;
    while (sigwait(&signals, &number) != 0)
    {}
    const std::size_t removed = itk::LinesOfCurvature::RemoveUncommittedOutputs();
    std::fprintf(stderr,
                 "polyp-cad: interrupted (%s); %zu unfinished output(s) removed\n",
                 number == SIGINT    ? "SIGINT"
                 : number == SIGTERM ? "SIGTERM"
                                     : "SIGHUP",
                 removed);
    std::fflush(stderr);
    ::_exit(128 + number);
  }).detach();
}

} // namespace polypcad

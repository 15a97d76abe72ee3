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
#ifndef PolypCadInterrupt_h
#define PolypCadInterrupt_h

namespace polypcad {

/** Crash-safe outputs on an interrupt: blocks SIGINT, SIGTERM and SIGHUP in every thread of the process
 * and waits for them on a thread of its own.  When one arrives, the unfinished outputs (the temporary
 * files and folders of AtomicFileWriter / AtomicOutputFolder) are removed, a Commit() in progress is let
 * finish, one line is printed, and the process ends with status 128 + the signal's number (130 for
 * SIGINT, 143 for SIGTERM).  A target therefore is either its old self, absent, or the whole new result.
 * Call first thing in main(), before any other thread is started (threads inherit the blocked signals). */
void
InstallInterruptHandler();

} // namespace polypcad

#endif

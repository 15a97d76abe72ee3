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
#ifndef itkOutputFolderPolicy_h
#define itkOutputFolderPolicy_h

#include "LinesOfCurvatureCADExport.h"

#include <ostream>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

/** The rules for where results may be written, shared by every writer of the module and every command of
 * polyp-cad: an output never overlaps an input, a result folder says in a manifest which of its files the
 * program wrote (and only those are ever replaced or removed), a folder holding anything else or the result
 * of another input is written only when forced, and temporaries left by dead processes are cleared.
 * AtomicOutputFolder (itkAtomicOutputFolder.h) applies the folder rules; the functions here are its parts
 * and serve the single-file outputs. */

/** The file, inside a result folder, that holds its manifest. */
LinesOfCurvatureCAD_EXPORT extern const char * const OutputManifestFileName;

/** \struct OutputManifest
 * \brief What a result folder records about the run that wrote it: the program, the command and its
 * arguments, the input (its canonical path, and the series and study instance UIDs when it is a DICOM
 * series), and every file and folder the run wrote there.  Written as JSON into OutputManifestFileName. */
struct LinesOfCurvatureCAD_EXPORT OutputManifest
{
  std::string              Program{ "polyp-cad" };
  std::string              Version;
  std::string              Command;   ///< the kind of result: "detect", "study" or "phantom"
  std::vector<std::string> Arguments; ///< the command line after the program's name (sub-command first)
  std::string              Input;     ///< canonical path of the input; empty when there is none
  std::string              SeriesInstanceUID;
  std::string              StudyInstanceUID;
  /** Paths relative to the folder, '/'-separated, sorted; folders end in '/'.  The manifest itself is not
   * listed. */
  std::vector<std::string> Entries;
  /** False only while a commit is under way: a folder whose manifest says false was left by a process that
   * was killed while moving files (every file it lists, old or new, is the program's own). */
  bool Complete{ true };

  /** The JSON text of the manifest file. */
  std::string
  ToJson() const;
  /** Parses a manifest; throws itk::ExceptionObject (one line, naming `source`) on anything that is not
   * one, including an entry that is absolute, empty or has a "." or ".." component (it would name a file
   * outside the folder). */
  static OutputManifest
  FromJson(const std::string & text, const std::string & source);

  /** Whether `other` is a result of the same program and command on the same input.  The input is the
   * series instance UID when either has one (a DICOM series), else the canonical input path. */
  bool
  SameInputAs(const OutputManifest & other) const;
  /** "polyp-cad detect on series 1.2.3", "polyp-cad study on /data/cohort", "polyp-cad phantom". */
  std::string
  Describe() const;
};

/** The canonical real path: absolute, symbolic links resolved in the part that exists, "." and ".."
 * removed from the rest.  Never throws; an empty path is ".". */
LinesOfCurvatureCAD_EXPORT std::string
                           CanonicalPath(const std::string & path);

/** Where an output lies relative to an input. */
enum class PathOverlap
{
  Apart,    ///< neither holds the other
  Same,     ///< one file or folder (also through a hard link or bind mount)
  Inside,   ///< the output lies inside the input folder
  Contains, ///< the output is a folder holding the input
};

/** Compares canonical real paths, and the existing ancestors of each by device and inode. */
LinesOfCurvatureCAD_EXPORT PathOverlap
ComparePaths(const std::string & output, const std::string & input);

/** Whether `name` is one of the temporaries the module makes for `targetName` (a file or folder name
 * without its folder): ".<targetName>.tmp.<pid>", optionally followed by ".<n>" (AtomicFileWriter),
 * ".old" or ".removing" (AtomicOutputFolder); sets `pid`.  Nothing else matches. */
LinesOfCurvatureCAD_EXPORT bool
ParseTemporaryName(const std::string & name, const std::string & targetName, long & pid);

/** Whether a process of that id exists (kill(pid, 0) does not fail with ESRCH). */
LinesOfCurvatureCAD_EXPORT bool
ProcessIsAlive(long pid);

/** Removes the temporaries of `target` beside it (ParseTemporaryName) whose process is no longer alive,
 * with one line each on `log` (may be null) after `logPrefix`.  Temporaries of live processes, including
 * this one, are left alone.  Returns the names removed. */
LinesOfCurvatureCAD_EXPORT std::vector<std::string>
RemoveStaleTemporaries(const std::string & target, std::ostream * log, const std::string & logPrefix = "");

/** How an AtomicOutputFolder treats an existing folder at its target. */
struct LinesOfCurvatureCAD_EXPORT OutputFolderOptions
{
  /** Write a manifest into the folder at Commit() (with Record and the entries written), and recognise the
   * program's own files in an existing folder by its manifest.  Off for a folder whose readers would trip
   * over an extra file (a DICOM series): an existing folder must then be empty, or Force given (nothing in
   * it is replaced). */
  bool WriteManifest{ true };
  /** Write into an existing folder that holds files the program did not write (they are kept, never
   * replaced) or the result of another input or command (its files are replaced). */
  bool Force{ false };
  /** The run, for the manifest and for comparing with an existing result; an empty Command skips that
   * comparison (CheckOutputFolder before the input is read). */
  OutputManifest Record;
  /** Notes (stale temporaries removed), one line each; may be null. */
  std::ostream * Log{ nullptr };
  std::string    LogPrefix;
};

/** What an existing output folder holds, measured against its manifest. */
struct LinesOfCurvatureCAD_EXPORT OutputFolderContents
{
  bool Exists{ false };
  /** A manifest that parses (Manifest holds it); ManifestProblem says why one present does not. */
  bool           HasManifest{ false };
  OutputManifest Manifest;
  std::string    ManifestProblem;
  /** Entries present that the manifest lists (the program's own), and the rest; relative, folders end in
   * '/', sorted.  A folder the manifest does not list counts as one foreign entry (its contents are not
   * listed); symbolic links are entries of their own, never followed. */
  std::vector<std::string> Own;
  std::vector<std::string> Foreign;
};

/** Walks an existing folder (nothing when it does not exist). */
LinesOfCurvatureCAD_EXPORT OutputFolderContents
InspectOutputFolder(const std::string & folder);

/** Checks that a result may be written at `folder` under `options`; throws itk::ExceptionObject with one
 * line otherwise: the parent folder is missing, the target is a file or a mount point, it holds entries
 * the program did not write (unless Force), it holds the result of another input or command (unless
 * Force; only when options.Record.Command is set), or, without a manifest, it is not empty (unless
 * Force).  Changes nothing. */
LinesOfCurvatureCAD_EXPORT void
CheckOutputFolder(const std::string & folder, const OutputFolderOptions & options);

/** Checks a single-file output: not an existing folder, its folder exists, and an existing file only with
 * `force` (a single file carries no manifest, so the program cannot tell its own from anyone else's).
 * Throws itk::ExceptionObject with one line. */
LinesOfCurvatureCAD_EXPORT void
CheckOutputFile(const std::string & file, bool force);

/** The second half of AtomicOutputFolder::Commit() (call it through that): writes the manifest into the
 * complete `temporary` folder, then puts the result at `target` (canonical; `name` is the folder as the
 * user named it, for messages).  An absent target is the temporary folder renamed.  An existing one is
 * checked again (CheckOutputFolder: it may have changed during the run) and kept: the program's old
 * entries listed in its manifest are moved out, the new ones moved in (a new folder whole, or merged into
 * a folder of that name), old folders of the program's left empty removed; nothing else in it is touched,
 * and an entry of another origin where a new one must go stops the commit before anything moves.  While
 * files move the manifest lists the old and the new ones ("complete": false), so a process killed then
 * leaves every file of the program's known as such; any other failure moves everything back.  Commits of
 * processes into the same parent folder take turns (an advisory lock on it).  Throws itk::ExceptionObject
 * with one line. */
LinesOfCurvatureCAD_EXPORT void
CommitOutputFolder(const std::string &         temporary,
                   const std::string &         target,
                   const std::string &         name,
                   const OutputFolderOptions & options);

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

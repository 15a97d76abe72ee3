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
#ifndef itkLinesOfCurvatureIO_h
#define itkLinesOfCurvatureIO_h

#include "LinesOfCurvatureExport.h"
#include "itkOutputFolderPolicy.h"

#include <array>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {

/** Reads a points file: a header line naming the columns x, y, z (in any order, other columns ignored),
 * then one point per line in mm.  Blank lines and lines starting with '#' are skipped.  Throws
 * itk::ExceptionObject with the file name and line number on a missing header column, a bad number,
 * a missing field or a non-finite value. */
LinesOfCurvature_EXPORT std::vector<std::array<double, 3>>
                        ReadPointsCsv(const std::string & fileName);

/** The same, from text already in memory (`sourceName` names it in messages). */
LinesOfCurvature_EXPORT std::vector<std::array<double, 3>>
                        ParsePointsCsv(const std::string & text, const std::string & sourceName);

/** A CSV file with a header: column names and rows of text fields (no quoting: the module's own files). */
struct CsvTable
{
  std::vector<std::string>              Columns;
  std::vector<std::vector<std::string>> Rows;
  std::vector<std::size_t>              Lines; ///< the line number (from 1) of each row in its source
  /** Index of a column; throws "<source>: no column 'name'" when absent. */
  std::size_t
  Column(const std::string & name, const std::string & source) const;
};

/** Reads a CSV table; throws with file and line on a row whose field count differs from the header's. */
LinesOfCurvature_EXPORT CsvTable
ReadCsvTable(const std::string & fileName);
/** The same, from text already in memory (`sourceName` names it in messages). */
LinesOfCurvature_EXPORT CsvTable
ParseCsvTable(const std::string & text, const std::string & sourceName);

/** A finite number from a CSV field; throws with the context on anything else. */
LinesOfCurvature_EXPORT double
ParseCsvNumber(const std::string & field, const std::string & context);

/** \class AtomicFileWriter
 * \brief Writes a file under a temporary name beside the target and renames it into place on Commit():
 * a reader never sees a half-written file, and a failed or interrupted run leaves the old file (or no
 * file) behind.  The destructor removes an uncommitted temporary. */
class LinesOfCurvature_EXPORT AtomicFileWriter
{
public:
  explicit AtomicFileWriter(std::string target);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter &) = delete;
  AtomicFileWriter &
  operator=(const AtomicFileWriter &) = delete;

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

/** \class AtomicOutputFolder
 * \brief An output folder that appears whole or not at all, and never costs a file the program did not
 * write: files are written into a temporary folder beside the target (".<name>.tmp.<pid>"), and Commit()
 * puts them in place.  An absent target is the temporary folder renamed; an existing one is kept and only
 * the entries its manifest lists are replaced (CommitOutputFolder, itkOutputFolderPolicy.h).  The
 * constructor applies the output-folder policy (CheckOutputFolder: a folder holding other files, or the
 * result of another input, is refused unless options.Force) and removes the temporaries of `target` left
 * by processes that are gone (noted on options.Log).  The destructor removes an uncommitted temporary
 * folder (an interrupted or failed run leaves the old result, or nothing). */
class LinesOfCurvature_EXPORT AtomicOutputFolder
{
public:
  /** Throws itk::ExceptionObject (one line) when the policy refuses the target, the parent folder does
   * not exist or the temporary folder cannot be made. */
  explicit AtomicOutputFolder(std::string target, OutputFolderOptions options = {});
  ~AtomicOutputFolder();
  AtomicOutputFolder(const AtomicOutputFolder &) = delete;
  AtomicOutputFolder &
  operator=(const AtomicOutputFolder &) = delete;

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
  OutputWriteScope(const OutputWriteScope &) = delete;
  OutputWriteScope &
  operator=(const OutputWriteScope &) = delete;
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

} // end namespace LinesOfCurvature
} // end namespace itk

#endif

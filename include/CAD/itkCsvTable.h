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
#ifndef itkCsvTable_h
#define itkCsvTable_h

#include "LinesOfCurvatureCADExport.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

/** Reads a points file: a header line naming the columns x, y, z (in any order, other columns ignored),
 * then one point per line in mm.  Blank lines and lines starting with '#' are skipped.  Throws
 * itk::ExceptionObject with the file name and line number on a missing header column, a bad number,
 * a missing field or a non-finite value. */
LinesOfCurvatureCAD_EXPORT std::vector<std::array<double, 3>>
                           ReadPointsCsv(const std::string & fileName);

/** The same, from text already in memory (`sourceName` names it in messages). */
LinesOfCurvatureCAD_EXPORT std::vector<std::array<double, 3>>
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
LinesOfCurvatureCAD_EXPORT CsvTable
ReadCsvTable(const std::string & fileName);
/** The same, from text already in memory (`sourceName` names it in messages). */
LinesOfCurvatureCAD_EXPORT CsvTable
ParseCsvTable(const std::string & text, const std::string & sourceName);

/** A finite number from a CSV field; throws with the context on anything else. */
LinesOfCurvatureCAD_EXPORT double
ParseCsvNumber(const std::string & field, const std::string & context);


} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

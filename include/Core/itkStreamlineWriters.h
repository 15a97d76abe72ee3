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
#ifndef itkStreamlineWriters_h
#define itkStreamlineWriters_h

#include "LinesOfCurvatureExport.h"
#include "itkStreamlineSet.h"

#include <ostream>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

/** An extra cell array for the .vtp file: one value per streamline of the written set (e.g. the CAD
 * candidate a line belongs to, or whether the feature calculator selected it). */
struct StreamlineCellArray
{
  std::string         Name;
  std::vector<double> Values;
};

/** Writes streamlines as a VTK XML PolyData file (.vtp, ASCII, written without VTK) that ParaView and
 * 3D Slicer open: one polyline per streamline (a closed one repeats its first point), point arrays
 * Normals (3 components), k1, k2 (1/mm), cell arrays line (index in the set), family (0 max, 1 min),
 * closed (0/1), length (mm), closure_gap (mm, -1 when open), backward_stop and forward_stop (the
 * StreamlineStopReason codes), then the `extra` cell arrays (Float64).  Points in physical (LPS) mm.
 * Throws when an extra array's length differs from the number of streamlines. */
LinesOfCurvature_EXPORT void
WriteStreamlinesVTP(std::ostream &                           out,
                    const std::vector<Streamline> &          streamlines,
                    const std::vector<StreamlineCellArray> & extra = {});

/** The same polylines and arrays as a legacy VTK polydata file (.vtk, ASCII, version 4.2 layout) for tools
 * that prefer it: NORMALS, and the other point and cell arrays as FIELD data. */
LinesOfCurvature_EXPORT void
WriteStreamlinesVTK(std::ostream & out, const std::vector<Streamline> & streamlines);

/** Writes streamlines as CSV, header `line,family,closed,x,y,z,nx,ny,nz,k1,k2`, one row per point in
 * tracing order; family is "max" or "min", closed 0 or 1. */
LinesOfCurvature_EXPORT void
WriteStreamlinesCSV(std::ostream & out, const std::vector<Streamline> & streamlines);

/** The same into a file, through an AtomicFileWriter (written beside the target, renamed into place);
 * throws itk::ExceptionObject when the file cannot be written. */
LinesOfCurvature_EXPORT void
WriteStreamlinesVTPFile(const std::string &                      fileName,
                        const std::vector<Streamline> &          streamlines,
                        const std::vector<StreamlineCellArray> & extra = {});
LinesOfCurvature_EXPORT void
WriteStreamlinesVTKFile(const std::string & fileName, const std::vector<Streamline> & streamlines);
LinesOfCurvature_EXPORT void
WriteStreamlinesCSVFile(const std::string & fileName, const std::vector<Streamline> & streamlines);

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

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
#ifndef itkDicomFileCheck_h
#define itkDicomFileCheck_h

#include "LinesOfCurvatureCADExport.h"

#include <string>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

/** Checks, before GDCM parses a file, that every data element of a DICOM file fits inside the file.
 *
 * GDCM 3.0 allocates an element's value by its declared length before reading it: a damaged or hostile
 * file of a few bytes that declares a 4 GB element makes the reader allocate (and zero) 4 GB (found by
 * fuzzing, test/fuzz/regressions/DicomFile/).  This walk reads only the element headers (tag, VR, length),
 * seeking over the values: the file meta group (explicit VR little endian, after the 128-byte preamble
 * and "DICM" when present), then the data set in the transfer syntax the meta group names (implicit or
 * explicit VR, little or big endian; guessed from the first element when there is no meta group),
 * descending into sequences and items of defined and undefined length and into encapsulated pixel data
 * (fragments).  The walk is bounded: every element advances by at least 8 bytes.  Like GDCM it falls back to implicit
 * VR little endian when the declared encoding does not walk.  A deflated data set (1.2.840.10008.1.2.1.99) is inflated
 * in memory (refused when it does not inflate or would inflate beyond the memory budget) and walked as explicit VR
 * little endian.
 *
 * \param fileName  the file
 * \param problem   receives, when the file is refused, one line saying which element does not fit
 * \return true when the file can be handed to GDCM: every declared length fits inside the file (or the
 *         enclosing item), no element header is cut off (GDCM 3.0 asserts, i.e. aborts, on a file of a
 *         few bytes: found by fuzzing), the data set holds at least one element, and nesting is at most
 *         32 levels. */
LinesOfCurvatureCAD_EXPORT bool
DicomElementLengthsFit(const std::string & fileName, std::string & problem);

/** A DICOM string value as it means: without the padding (trailing spaces and NULs) and leading spaces. */
LinesOfCurvatureCAD_EXPORT std::string
                           TrimDicomValue(std::string value);

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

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
#ifndef itkCTVolumeReader_h
#define itkCTVolumeReader_h

#include "LinesOfCurvatureExport.h"
#include "itkImage.h"

#include <ostream>
#include <string>

namespace itk {
namespace LinesOfCurvature {

/** The volume type every command works on: HU (or the file's own units) as float, physical LPS mm. */
using CTImageType = Image<float, 3>;

/** Options of ReadCTVolume. */
struct CTReadOptions
{
  /** DICOM folders: the series to read; empty picks the CT series with the most slices. */
  std::string SeriesUID;
  /** Where decisions taken while reading are reported (one line each); may be null. */
  std::ostream * Log{ nullptr };
};

/** Reads a 3-D scalar volume from a file ITK reads (.nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, ...) or
 * from a folder holding a DICOM series.  Throws itk::ExceptionObject with a one-line message for a
 * missing path, an unreadable file, a 2-D image, a multi-component image, or a folder without a
 * usable series. */
LinesOfCurvature_EXPORT CTImageType::Pointer
                        ReadCTVolume(const std::string & path, const CTReadOptions & options = {});

} // end namespace LinesOfCurvature
} // end namespace itk

#endif

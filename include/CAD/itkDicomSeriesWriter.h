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
#ifndef itkDicomSeriesWriter_h
#define itkDicomSeriesWriter_h

#include "itkCTVolumeReader.h"

#include <string>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

/** What WriteCTDicomSeries puts into the files besides the image. Empty UIDs are generated (GDCM's UID
 * generator); the same study UID with another series UID makes a second series of the same study. */
struct DicomSeriesOptions
{
  std::string PatientName{ "PHANTOM^COLON" };
  std::string PatientID{ "LOC-PHANTOM" };
  std::string StudyInstanceUID;
  std::string SeriesInstanceUID;
  std::string FrameOfReferenceUID;
  std::string StudyDescription{ "CT colonography (synthetic)" };
  std::string SeriesDescription{ "colon phantom" };
  std::string Modality{ "CT" };
  int         SeriesNumber{ 1 };
  /** When set, SOP instance k (from 1) gets the UID `SOPInstanceUIDRoot.k` instead of a generated one:
   * with the three UIDs above and SeriesDateTime, a series written twice is the same byte for byte
   * (reproducible test data, fuzz seeds). */
  std::string SOPInstanceUIDRoot;
  /** Series / study date and time as YYYYMMDDHHMMSS (UTC); empty: the time of writing. */
  std::string SeriesDateTime;
  /** Stored value = round(HU) - RescaleIntercept as signed 16 bit, RescaleSlope 1. */
  int RescaleIntercept{ -1024 };
  /** SliceThickness (mm, the width of the slice sensitivity profile); 0: the slice spacing. */
  double SliceThickness{ 0.0 };
  /** PatientPosition (HFS, HFP, FFS, FFP, ...); empty: not written. */
  std::string PatientPosition;
};

/** Writes a CT volume (HU) as a DICOM series, one CT Image Storage file per slice (IM00001.dcm, ...)
 * through ITK's GDCMImageIO and ImageSeriesWriter, with the tags a viewer and a PACS need: patient,
 * study, series, frame-of-reference and SOP instance UIDs, SOP class, Modality, ImagePositionPatient,
 * ImageOrientationPatient (from the direction cosines, any orthonormal ones: axial, coronal, sagittal or
 * oblique; ImageType says AXIAL only for an axial grid), PixelSpacing, SliceThickness and SpacingBetweenSlices,
 * PatientPosition when given, RescaleSlope / RescaleIntercept / RescaleType HU, InstanceNumber,
 * SliceLocation.  HU are rounded to integers and clamped to what 16 bits hold.
 *
 * The series is written into a temporary folder beside `folder` and renamed into place when complete
 * (AtomicOutputFolder, without a manifest); an existing folder must be empty and is kept (the files move
 * into it), one that holds anything is refused: nothing is ever replaced.  Throws itk::ExceptionObject
 * (one line) on failure, leaving no partial folder behind.  Returns the series instance UID written. */
LinesOfCurvatureCAD_EXPORT std::string
WriteCTDicomSeries(const CTImageType * image, const std::string & folder, const DicomSeriesOptions & options = {});

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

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
#ifndef itkDicomSeriesStages_h
#define itkDicomSeriesStages_h

#include "LinesOfCurvatureCADExport.h"
#include "itkCTVolumeReader.h"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

class SharedMemoryBlock;

/** The stages of reading a DICOM series folder into a CT volume, in the order ReadCTVolume runs them:
 * ListFiles, ScreenFiles, ScanHeaders, PickSeries, MajorityGeometry, DecodeSlices, DropDuplicateSlices,
 * MeasureSliceSpacing, MeasureTilt, AssembleVolume.  Each stage appends the decisions it takes to `notes`
 * (one line each, without the folder's name, which ReadCTVolume puts in front), and throws
 * itk::ExceptionObject with a one-line message naming `folder` when the series cannot be read.  The stages
 * that touch files (ListFiles, ScreenFiles, ScanHeaders, DecodeSlices) use GDCM only in child processes or on
 * files that passed ScreenFiles; the others work on the headers and pixels already read. */
namespace DicomSeries {

/** List: the files of `folder`, sorted by path.  DICOMDIR is an index, not a slice.  A folder holding no files but
 * sub-folders (a CD or export layout) is searched six levels deep, without following links, and without the
 * hidden entries of the sub-folders.
 * Throws when no file is found. */
LinesOfCurvatureCAD_EXPORT std::vector<std::string>
                           ListFiles(const std::string & folder, std::vector<std::string> & notes);

/** Screen: the files that may be handed to GDCM's header scanner, in their order: those whose every element fits
 * inside the file (DicomElementLengthsFit) and whose scan by GDCM in a child process does not abort or hang. */
LinesOfCurvatureCAD_EXPORT std::vector<std::string>
                           ScreenFiles(const std::vector<std::string> & files);

/** The header attributes of one file that the reader uses, as GDCM's scanner reads them; an attribute the file
 * does not have is empty (std::nullopt).  Multi-valued attributes keep their backslashes. */
struct DicomFileHeader
{
  std::string                File;
  std::optional<std::string> SeriesInstanceUID, Modality, SeriesDescription;
  std::optional<std::string> ImagePositionPatient, ImageOrientationPatient, Rows, Columns, InstanceNumber;
  std::optional<std::string> GantryDetectorTilt, NumberOfFrames, SamplesPerPixel, PixelSpacing;
  std::optional<std::string> SOPClassUID, SOPInstanceUID;
};

/** Scan: the headers of the `screened` files, in the order of `files`.  Every other file of `files` is reported as
 * damaged (it has the DICOM preamble) or as not DICOM.  Throws when no file is DICOM. */
LinesOfCurvatureCAD_EXPORT std::vector<DicomFileHeader>
                           ScanHeaders(const std::string &              folder,
                                       const std::vector<std::string> & files,
                                       const std::vector<std::string> & screened,
                                       std::vector<std::string> &       notes);

/** The series chosen and its grayscale files. */
struct DicomSeriesChoice
{
  std::string                  SeriesInstanceUID;
  std::vector<DicomFileHeader> Files;
};

/** Pick series: the series named by `seriesUID` (an error lists the series present when it is not there; a
 * series that is not CT is read as asked, with a note), or without one the CT series with the most files (the
 * others are listed; no CT series is an error that names the series found).  Of its files those with other
 * than one sample per pixel are dropped; none left is an error. */
LinesOfCurvatureCAD_EXPORT DicomSeriesChoice
PickSeries(const std::string &                  folder,
           const std::vector<DicomFileHeader> & headers,
           const std::string &                  seriesUID,
           std::vector<std::string> &           notes);

/** The number of frames when `choice` is one multi-frame file (read as a volume by itself), else 0. */
LinesOfCurvatureCAD_EXPORT long
MultiFrameCount(const DicomSeriesChoice & choice);

/** One slice of the series: its header and, once decoded, its pixels (HU). */
struct DicomSlice
{
  std::string              Name;
  std::array<double, 3>    Position{};
  std::array<double, 6>    Orientation{};
  unsigned                 Rows{ 0 }, Columns{ 0 };
  long                     Instance{ 0 };
  std::string              SOPClassUID, SOPInstanceUID;
  double                   Along{ 0 }; ///< position along the slice normal, mm
  Image<float, 2>::Pointer Pixels;
  /** The slice's place in DicomSliceStack::PixelStore, where DecodeSlices decoded it (its pixels lie at
   * StoreIndex * Rows * Columns floats); -1 before decoding. */
  long StoreIndex{ -1 };
};

/** The slices of a series on their common grid. */
struct DicomSliceStack
{
  std::string                        SeriesInstanceUID;
  std::vector<DicomSlice>            Slices;                    ///< sorted along the normal, then by InstanceNumber
  std::array<double, 3>              Row{}, Column{}, Normal{}; ///< unit direction cosines; Normal = Row x Column
  double                             GantryTiltTag{ 0.0 }; ///< the largest |GantryDetectorTilt| of the files, degrees
  std::shared_ptr<SharedMemoryBlock> PixelStore; ///< the decoded pixels of every slice (the first's also apart)
};

/** Majority geometry: every file must have a valid PixelSpacing (else an error: a 1 mm guess would misplace every
 * mark); files without a usable position, orientation or size are dropped, and so are those whose size or
 * orientation differs from the majority's.  The orientation must be two orthogonal unit vectors.  The slices
 * are sorted by their position along the slice normal, ties by InstanceNumber. */
LinesOfCurvatureCAD_EXPORT DicomSliceStack
MajorityGeometry(const std::string & folder, const DicomSeriesChoice & choice, std::vector<std::string> & notes);

/** Decode: the pixels of every slice (HU through each file's rescale), decoded by GDCM in a child process into
 * shared memory; slices whose pixels cannot be read, or that GDCM aborts or hangs on, are dropped.  Checks the
 * memory budget first. */
LinesOfCurvatureCAD_EXPORT void
DecodeSlices(const std::string & folder, DicomSliceStack & stack, std::vector<std::string> & notes);

/** Duplicates: of slices at the same position (within 1 µm along the normal) the first is kept. */
LinesOfCurvatureCAD_EXPORT void
DropDuplicateSlices(DicomSliceStack & stack, std::vector<std::string> & notes);

/** The slice grid of the volume: Count slices Step mm apart from the first slice's position. */
struct DicomSliceSpacing
{
  double   Step{ 0.0 };
  unsigned Count{ 0 };
  bool     Uniform{ true };
};

/** Spacing: the median step between consecutive positions (SliceThickness is not used).  Gaps or otherwise
 * non-uniform steps are reported (the volume is then resampled onto the uniform grid).  Fewer than two slices,
 * or a span of more than 100000 steps, is an error. */
LinesOfCurvatureCAD_EXPORT DicomSliceSpacing
MeasureSliceSpacing(const std::string & folder, const DicomSliceStack & stack, std::vector<std::string> & notes);

/** The in-plane offset of every slice's position from the first one's, along Row (U) and Column (V), mm; zero
 * when the slices are not tilted. */
struct DicomSliceTilt
{
  bool                Tilted{ false };
  std::vector<double> U, V;
};

/** Tilt: a drift of the positions in-plane from slice to slice of more than 5 % of a pixel (a gantry tilt or a
 * sheared stack) is corrected in AssembleVolume; it, and a non-zero GantryDetectorTilt, are reported. */
LinesOfCurvatureCAD_EXPORT DicomSliceTilt
MeasureTilt(const DicomSliceStack & stack, std::vector<std::string> & notes);

/** Assemble: the volume on the orthogonal grid of the first slice (origin its position, direction (Row, Column,
 * Normal), spacing (pixel spacing, Step)), each plane interpolated linearly between its neighbouring slices and,
 * for a tilted stack, bilinearly within them (-1024 HU outside the scanned field).  The metadata dictionary is
 * the first slice's, with the SOP Class and Instance UIDs of the slices (SliceSOPInstanceUIDsKey).  Releases the
 * slices' pixels as it goes. */
LinesOfCurvatureCAD_EXPORT CTImageType::Pointer
AssembleVolume(DicomSliceStack & stack, const DicomSliceSpacing & grid, const DicomSliceTilt & tilt);

} // end namespace DicomSeries
} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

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

#include "LinesOfCurvatureCADExport.h"
#include "itkImage.h"
#include "itkImageSource.h"

#include <ostream>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

/** The volume type every command works on: HU (or the file's own units) as float, physical LPS mm. */
using CTImageType = Image<float, 3>;

/** Options of ReadCTVolume. */
struct CTReadOptions
{
  /** DICOM folders: the series to read; empty picks the CT series with the most slices. */
  std::string SeriesUID;
  /** Where decisions taken while reading are reported (one line each); may be null. */
  std::ostream * Log{ nullptr };
  /** DICOM folders: hold the standard error stream while reading and write it out without the notes GDCM's JPEG
   * codec prints on every 12-bit lossy slice it decodes.  false leaves standard error alone (a fuzzer or a debugger
   * wants every byte as it comes).  Default true. */
  bool HoldCodecNotes{ true };
};

/** Keys of the two entries ReadCTVolume adds to the metadata dictionary of a volume read from a DICOM series
 * folder: the SOP Class UIDs and the SOP Instance UIDs of the slice files the volume was made of, in slice order
 * (along the slice normal), separated by backslashes.  The rest of the dictionary is the first slice's attributes
 * as GDCM reads them ("0020|000d", ...). */
constexpr const char * SliceSOPClassUIDsKey = "LinesOfCurvature|SliceSOPClassUIDs";
constexpr const char * SliceSOPInstanceUIDsKey = "LinesOfCurvature|SliceSOPInstanceUIDs";

/** One DICOM instance a volume was read from. */
struct CTSliceReference
{
  std::string SOPClassUID;
  std::string SOPInstanceUID;
};

/** The instances a volume was read from, in slice order: the lists of SliceSOPInstanceUIDsKey, or for a volume
 * read from a single DICOM file (multi-frame) its own SOP Class and Instance UIDs; empty for other files. */
LinesOfCurvatureCAD_EXPORT std::vector<CTSliceReference>
                           VolumeSliceReferences(const MetaDataDictionary & dictionary);

/** Reads a 3-D scalar volume from a file ITK reads (.nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, ...) or
 * from a folder holding a DICOM series.  Throws itk::ExceptionObject with a one-line message for a
 * missing path, an unreadable file, a 2-D image, a multi-component image, or a folder without a
 * usable series.
 *
 * A DICOM folder (its files, not sub-folders) is read as follows; every decision is reported on
 * options.Log, one line each, prefixed by the folder:
 * - GDCM's scanner reads the headers of every file; files that are not DICOM are ignored (reported).
 * - Files are grouped by SeriesInstanceUID.  With options.SeriesUID that series is read (an error lists the
 *   series present when it is not there); otherwise the CT series (Modality CT) with the most files;
 *   other series and non-CT series are listed and skipped.  Without any CT series it is an error that
 *   names the series found and --series.
 * - Within the series: files without ImagePositionPatient / ImageOrientationPatient, or whose size or
 *   orientation differs from the majority, are dropped.  Slices are sorted by their position along the
 *   slice normal (row x column direction); slices at the same position are duplicates: the first (by
 *   InstanceNumber, then file name) is kept.  A slice whose pixels cannot be read (e.g. a truncated file)
 *   is dropped.
 * - The slice spacing is the median distance between consecutive positions (SliceThickness is not used).
 *   Gaps (missing slices) or otherwise non-uniform spacing are reported and the volume is resampled onto
 *   a uniform grid at that spacing by linear interpolation between the neighbouring slices.
 * - A gantry tilt (positions drifting in-plane from slice to slice, or a non-zero GantryDetectorTilt) is
 *   reported and corrected: each slice is resampled onto the orthogonal grid of the first one (bilinear;
 *   outside the scanned field -1024 HU).
 * - Values are HU through each file's RescaleSlope / RescaleIntercept.  Origin = position of the first
 *   slice, direction = (row, column, normal), spacing = (PixelSpacing column, row, slice spacing).
 * - The metadata dictionary holds the first slice's attributes and the SOP Class and Instance UIDs of the slices
 *   used, in slice order (SliceSOPInstanceUIDsKey, VolumeSliceReferences).
 * - A single multi-frame file is read as a volume as it is.  Fewer than two usable slices is an error.
 * - Every file is walked by DicomElementLengthsFit before GDCM sees it; GDCM's header scan and its pixel
 *   decoding then run in a child process (RunIsolated), so a file GDCM 3.0 aborts on (Debian builds it with
 *   assertions) is reported and dropped instead of ending the caller. */
LinesOfCurvatureCAD_EXPORT CTImageType::Pointer
                           ReadCTVolume(const std::string & path, const CTReadOptions & options = {});

} // end namespace Dicom
} // end namespace LinesOfCurvature

/** \class CTVolumeReader
 * \brief ReadCTVolume as a pipeline source: a DICOM series folder (read stage by stage, itkDicomSeriesStages.h)
 * or a volume file ITK reads, as an Image<float, 3> in HU and physical LPS mm.
 *
 * The whole volume is read when the output's information is asked for after a change (a DICOM series' geometry
 * is known only once its slices are sorted, deduplicated and checked for tilt); GenerateData hands it on.  The
 * decisions taken while reading (one line each, without the path) are kept in GetNotes().  Errors are thrown as
 * ReadCTVolume throws them: one line naming the path.
 * \ingroup LinesOfCurvature */
class LinesOfCurvatureCAD_EXPORT CTVolumeReader : public ImageSource<Image<float, 3>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CTVolumeReader);

  using Self = CTVolumeReader;
  using Superclass = ImageSource<Image<float, 3>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  using OutputImageType = Image<float, 3>;

  itkNewMacro(Self);
  itkTypeMacro(CTVolumeReader, ImageSource);

  /** A DICOM series folder or a volume file. */
  itkSetStringMacro(FileName);
  itkGetStringMacro(FileName);
  /** DICOM folders: the series to read; empty picks the CT series with the most slices. */
  itkSetStringMacro(SeriesInstanceUID);
  itkGetStringMacro(SeriesInstanceUID);
  /** DICOM folders: hold GDCM's codec notes off standard error while reading (CTReadOptions::HoldCodecNotes). */
  itkSetMacro(HoldCodecNotes, bool);
  itkGetConstMacro(HoldCodecNotes, bool);
  itkBooleanMacro(HoldCodecNotes);

  /** The decisions of the last read, one line each. */
  const std::vector<std::string> &
  GetNotes() const
  {
    return m_Notes;
  }

protected:
  CTVolumeReader() = default;
  ~CTVolumeReader() override = default;
  void
  GenerateOutputInformation() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::string              m_FileName;
  std::string              m_SeriesInstanceUID;
  bool                     m_HoldCodecNotes{ true };
  std::vector<std::string> m_Notes;
  OutputImageType::Pointer m_Volume; ///< read by GenerateOutputInformation, handed on by GenerateData
};

} // end namespace itk

#endif

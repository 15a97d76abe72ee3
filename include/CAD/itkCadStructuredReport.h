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
#ifndef itkCadStructuredReport_h
#define itkCadStructuredReport_h

#include "LinesOfCurvatureCADExport.h"
#include "itkCTVolumeReader.h"
#include "itkPolypCadPipeline.h"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Report {

/** One CAD mark as the structured reports carry it. */
struct CadReportFinding
{
  /** The candidate's id (candidates.csv, marks.json). */
  long Id{ 0 };
  /** Centre in LPS mm, in the frame of reference of the CT series the marks were found on. */
  std::array<double, 3> Position{ { 0.0, 0.0, 0.0 } };
  /** Diameter in mm (MarkDiameter). */
  double DiameterMm{ 0.0 };
  /** The scoring model's probability that the mark is a polyp, in [0, 1]; written as a percentage. */
  double Score{ 0.0 };
};

/** The marks of a CAD run in the order marks.json lists them (MarksByScore: highest score first). */
LinesOfCurvatureCAD_EXPORT std::vector<CadReportFinding>
                           CadReportFindings(const PolypCadResult & result);

/** What the reports say about the program that wrote them, and where they go. */
struct CadStructuredReportOptions
{
  /** General Equipment module (0008,0070), (0008,1090), (0018,1000), (0018,1020). */
  std::string Manufacturer{ "LinesOfCurvature" };
  std::string ManufacturerModelName{ "polyp-cad" };
  std::string DeviceSerialNumber{ "0" };
  /** Empty: the module's version (also for AlgorithmVersion). */
  std::string SoftwareVersions;
  /** Algorithm Name and Version of every finding (TID 4019); Algorithm Parameters (empty: none). */
  std::string AlgorithmName{ "LinesOfCurvature polyp CAD" };
  std::string AlgorithmVersion;
  std::string AlgorithmParameters;
  /** Series Description of the two new series; an integration tells a study that was already processed by them. */
  std::string ColonCadSeriesDescription{ "polyp-cad Colon CAD SR" };
  std::string MeasurementReportSeriesDescription{ "polyp-cad measurement report" };
  int         ColonCadSeriesNumber{ 901 };
  int         MeasurementReportSeriesNumber{ 902 };
};

/** The two reports as written. */
struct CadStructuredReportFiles
{
  std::string ColonCadFile;
  std::string ColonCadSOPInstanceUID;
  std::string MeasurementReportFile;
  std::string MeasurementReportSOPInstanceUID;
};

/** Checks that a CT volume carries what the reports need from its DICOM series (ReadCTVolume on a DICOM folder):
 * Study, Series and Frame of Reference UIDs, Modality CT and the slices' SOP Instance UIDs.  Throws
 * itk::ExceptionObject with a one-line message naming `source` and the first thing missing.  Call it before the
 * CAD run, so that a scan that cannot be reported on is refused before anything is computed. */
LinesOfCurvatureCAD_EXPORT void
CheckCadReportSource(const CTImageType * image, const std::string & source);

/** Writes the CAD marks of `image` as two DICOM structured reports (DCMTK's dcmsr), each through an
 * AtomicFileWriter (complete or absent):
 * - `colonCadFile`: a Colon CAD SR (SOP Class 1.2.840.10008.5.1.4.1.1.88.69, root template TID 4120): the image
 *   set's properties (frame of reference, study and series, modality, pixel spacing, slice spacing and thickness,
 *   the patient's position with respect to gravity), the CAD Processing and Findings Summary with one Single Image
 *   Finding "Polyp of colon" per mark (algorithm name and version, tracking identifier and UID, Certainty of
 *   Finding in %, the centre as a SCOORD3D POINT in the CT's frame of reference, the diameter in mm), and the
 *   summaries of detections (the series analysed) and analyses (none attempted);
 * - `measurementFile`: an Imaging Measurement Report (TID 1500, Comprehensive 3D SR): device observer context,
 *   the Image Library listing every CT instance the volume was read from, and one Measurement Group per mark
 *   (tracking identifier and UID, Finding "Polyp of colon", finding site colon, Image Region as a SCOORD3D POINT,
 *   Diameter in mm, Certainty of Finding in %).
 * Both are new series of the CT's study (series, SOP instance and tracking UIDs from DCMTK's UID generator under
 * its own root), with the patient and study attributes copied from the CT and the
 * CT instances listed as evidence.  Findings are in the order given (their rank is their tracking identifier);
 * none gives reports that say "without findings".  Throws itk::ExceptionObject (one line) on failure. */
LinesOfCurvatureCAD_EXPORT CadStructuredReportFiles
WriteCadStructuredReports(const CTImageType *                   image,
                          const std::vector<CadReportFinding> & findings,
                          const std::string &                   colonCadFile,
                          const std::string &                   measurementFile,
                          const CadStructuredReportOptions &    options = {});

/** One finding read back from a structured report. */
struct CadReportReadFinding
{
  /** "Single Image Finding" (Colon CAD SR) or "Measurement Group" (TID 1500). */
  std::string Kind;
  /** The finding's code (e.g. 68496003, SCT, "Polyp of colon"). */
  std::string FindingCode, FindingScheme, FindingMeaning;
  std::string TrackingIdentifier, TrackingUID;
  /** The SCOORD3D POINT (mm) and its Referenced Frame of Reference UID; HasPoint false when there is none. */
  bool                  HasPoint{ false };
  std::array<double, 3> Point{ { 0.0, 0.0, 0.0 } };
  std::string           FrameOfReferenceUID;
  /** Diameter (mm) and Certainty of Finding (%); NaN when absent. */
  double DiameterMm{ std::numeric_limits<double>::quiet_NaN() };
  double CertaintyPercent{ std::numeric_limits<double>::quiet_NaN() };
};

/** What ReadCadStructuredReport finds in a report. */
struct CadReportContents
{
  std::string SOPClassUID, SOPInstanceUID, StudyInstanceUID, SeriesInstanceUID, SeriesDescription, Modality;
  std::string Manufacturer, ManufacturerModelName, SoftwareVersions;
  /** The document title (root concept name's meaning) and the root's Template Identifier. */
  std::string Title, TemplateIdentifier;
  /** The Frame of Reference UID of the image set (Colon CAD SR) or of the Image Library (TID 1500), if given. */
  std::string FrameOfReferenceUID;
  /** SOP Instance UIDs of the IMAGE items of the content tree (the TID 1500 Image Library). */
  std::vector<std::string> ImageReferences;
  /** SOP Instance UIDs listed in the Current Requested Procedure Evidence Sequence. */
  std::vector<std::string>          EvidenceInstances;
  std::vector<CadReportReadFinding> Findings;
};

/** Reads the findings of a Colon CAD SR or a TID 1500 report by walking its content tree with DCMTK's dcmdata
 * (not the writer's code): every "Single Image Finding" and every "Measurement Group" with its point, frame of
 * reference, diameter, certainty and tracking identifiers.  Throws itk::ExceptionObject (one line) for a file
 * that is not a DICOM SR document. */
LinesOfCurvatureCAD_EXPORT CadReportContents
ReadCadStructuredReport(const std::string & file);

} // end namespace Report
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

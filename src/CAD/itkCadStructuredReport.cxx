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
#include "itkCadStructuredReport.h"
#include "itkDicomFileCheck.h"

#include "itkAtomicFileWriter.h"
#include "itkMetaDataObject.h"
#include "itksys/SystemTools.hxx"

#include "dcmtk/config/osconfig.h"
#include "dcmtk/dcmdata/dcdeftag.h"
#include "dcmtk/dcmdata/dcdict.h"
#include "dcmtk/dcmdata/dcfilefo.h"
#include "dcmtk/dcmdata/dcuid.h"
#include "dcmtk/dcmsr/dsrdoc.h"
#include "dcmtk/oflog/oflog.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>

#ifndef LOC_MODULE_VERSION
#  define LOC_MODULE_VERSION "unknown"
#endif

namespace itk {
namespace LinesOfCurvature {
inline namespace Report {

namespace {
[[noreturn]] void
Fail(const std::string & message)
{
  throw ExceptionObject(__FILE__, __LINE__, message, ITK_LOCATION);
}

/** DCMTK reports through its own logger on standard error; the reports' own failures are thrown as one line, so
 * its warnings are kept off the console (once per process). */
void
QuietDcmtk()
{
  static std::once_flag once;
  std::call_once(once, [] {
    OFLog::getLogger("dcmtk.dcmsr").setLogLevel(OFLogger::ERROR_LOG_LEVEL);
    OFLog::getLogger("dcmtk.dcmdata").setLogLevel(OFLogger::ERROR_LOG_LEVEL);
  });
  if (!dcmDataDict.isDictionaryLoaded())
  {
    Fail("DCMTK's data dictionary is not loaded (install DCMTK's dicom.dic or set DCMDICTPATH)");
  }
}

std::string
Tag(const MetaDataDictionary & dictionary, const char * key)
{
  std::string value;
  ExposeMetaData<std::string>(dictionary, key, value);
  return TrimDicomValue(value);
}

std::string
Decimal(double value, int decimals)
{
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string
NewUID()
{
  char uid[100];
  dcmGenerateUniqueIdentifier(uid, SITE_INSTANCE_UID_ROOT);
  return uid;
}

std::string
SOPInstanceUID(const DSRDocument & document)
{
  OFString uid;
  document.getSOPInstanceUID(uid);
  return uid.c_str();
}

/** A UID that stays the same for the same device: "2.25." and a 128-bit number from two FNV-1a hashes of the
 * device's identification, with the version and variant bits of a UUID (version 8, vendor-defined). */
std::string
DeviceUID(const CadStructuredReportOptions & options)
{
  const std::string text =
    options.Manufacturer + "\n" + options.ManufacturerModelName + "\n" + options.DeviceSerialNumber;
  auto hash = [&text](std::uint64_t h) {
    for (const unsigned char c : text)
    {
      h = (h ^ c) * 1099511628211ULL;
    }
    return h;
  };
  std::uint64_t high = hash(14695981039346656037ULL), low = hash(0x9e3779b97f4a7c15ULL);
  high = (high & ~0xF000ULL) | 0x8000ULL;                      // version 8
  low = (low & 0x3FFFFFFFFFFFFFFFULL) | 0x8000000000000000ULL; // variant 10
  unsigned __int128 value = (static_cast<unsigned __int128>(high) << 64) | low;
  std::string       digits;
  while (value > 0)
  {
    digits.insert(digits.begin(), static_cast<char>('0' + static_cast<int>(value % 10)));
    value /= 10;
  }
  return "2.25." + (digits.empty() ? std::string("0") : digits);
}

void
Check(const OFCondition & status, const std::string & what)
{
  if (status.bad())
  {
    Fail(what + ": " + status.text());
  }
}

/** Builds a content tree node by node: every node is added below a parent given by its id. */
class TreeBuilder
{
public:
  TreeBuilder(DSRDocumentTree & tree, std::string report)
      : m_Tree(tree)
      , m_Report(std::move(report))
  {}

  std::size_t
  Root(const DSRCodedEntryValue & title, const char * templateId)
  {
    const std::size_t id = m_Tree.addContentItem(DSRTypes::RT_isRoot, DSRTypes::VT_Container);
    if (id == 0)
    {
      Fail(m_Report + ": cannot start the content tree");
    }
    Check(m_Tree.getCurrentContentItem().setConceptName(title), m_Report + ": the document title");
    Check(m_Tree.getCurrentContentItem().setTemplateIdentification(templateId, "DCMR"),
          m_Report + ": the root template");
    return id;
  }
  std::size_t
  Container(std::size_t parent, DSRTypes::E_RelationshipType relation, const DSRCodedEntryValue & concept)
  {
    return Add(parent, relation, DSRTypes::VT_Container, concept);
  }
  std::size_t
  Text(std::size_t                  parent,
       DSRTypes::E_RelationshipType relation,
       const DSRCodedEntryValue & concept,
       const std::string & value)
  {
    const std::size_t id = Add(parent, relation, DSRTypes::VT_Text, concept);
    Check(m_Tree.getCurrentContentItem().setStringValue(value), Where(concept));
    return id;
  }
  std::size_t
  Uid(std::size_t                  parent,
      DSRTypes::E_RelationshipType relation,
      const DSRCodedEntryValue & concept,
      const std::string & uid)
  {
    const std::size_t id = Add(parent, relation, DSRTypes::VT_UIDRef, concept);
    Check(m_Tree.getCurrentContentItem().setStringValue(uid), Where(concept));
    return id;
  }
  std::size_t
  Code(std::size_t                  parent,
       DSRTypes::E_RelationshipType relation,
       const DSRCodedEntryValue & concept,
       const DSRCodedEntryValue & value)
  {
    const std::size_t id = Add(parent, relation, DSRTypes::VT_Code, concept);
    Check(m_Tree.getCurrentContentItem().setCodeValue(value), Where(concept));
    return id;
  }
  std::size_t
  Number(std::size_t                  parent,
         DSRTypes::E_RelationshipType relation,
         const DSRCodedEntryValue & concept,
         const std::string &        value,
         const DSRCodedEntryValue & unit)
  {
    const std::size_t id = Add(parent, relation, DSRTypes::VT_Num, concept);
    Check(m_Tree.getCurrentContentItem().setNumericValue(DSRNumericMeasurementValue(value, unit)), Where(concept));
    return id;
  }
  std::size_t
  Point(std::size_t                  parent,
        DSRTypes::E_RelationshipType relation,
        const DSRCodedEntryValue & concept,
        const std::array<double, 3> & point,
        const std::string &           frameOfReference)
  {
    const std::size_t            id = Add(parent, relation, DSRTypes::VT_SCoord3D, concept);
    DSRSpatialCoordinates3DValue value(DSRTypes::GT3_Point);
    value.getGraphicDataList().addItem(
      static_cast<Float32>(point[0]), static_cast<Float32>(point[1]), static_cast<Float32>(point[2]));
    Check(value.setFrameOfReferenceUID(frameOfReference), Where(concept));
    Check(m_Tree.getCurrentContentItem().setSpatialCoordinates3D(value), Where(concept));
    return id;
  }
  std::size_t
  Image(std::size_t parent, const CTSliceReference & slice)
  {
    const std::size_t id =
      m_Tree.gotoNode(parent) != 0
        ? m_Tree.addContentItem(DSRTypes::RT_contains, DSRTypes::VT_Image, DSRTypes::AM_belowCurrent)
        : 0;
    if (id == 0)
    {
      Fail(m_Report + ": cannot add an image reference");
    }
    Check(
      m_Tree.getCurrentContentItem().setImageReference(DSRImageReferenceValue(slice.SOPClassUID, slice.SOPInstanceUID)),
      m_Report + ": image " + slice.SOPInstanceUID);
    return id;
  }

private:
  std::size_t
  Add(std::size_t                  parent,
      DSRTypes::E_RelationshipType relation,
      DSRTypes::E_ValueType        type,
      const DSRCodedEntryValue & concept)
  {
    if (m_Tree.gotoNode(parent) == 0)
    {
      Fail(m_Report + ": no node " + std::to_string(parent) + " in the content tree");
    }
    const std::size_t id = m_Tree.addContentItem(relation, type, DSRTypes::AM_belowCurrent);
    if (id == 0)
    {
      Fail(m_Report + ": the IOD does not allow " + DSRTypes::valueTypeToDefinedTerm(type) + " \"" +
           concept.getCodeMeaning().c_str() + "\" here (" + DSRTypes::relationshipTypeToDefinedTerm(relation) + ")");
    }
    Check(m_Tree.getCurrentContentItem().setConceptName(concept), Where(concept));
    return id;
  }
  std::string
  Where(const DSRCodedEntryValue & concept) const
  {
    return m_Report + ": \"" + concept.getCodeMeaning().c_str() + "\"";
  }

  DSRDocumentTree & m_Tree;
  std::string       m_Report;
};

const DSRCodedEntryValue PolypOfColon("68496003", "SCT", "Polyp of colon");
const DSRCodedEntryValue Diameter("81827009", "SCT", "Diameter");
const DSRCodedEntryValue Millimetre("mm", "UCUM", "millimeter");
const DSRCodedEntryValue Percent("%", "UCUM", "Percent");
const DSRCodedEntryValue EnglishUS("en-US", "RFC5646", "English (US)");

/** What both reports take from the CT series. */
struct SourceSeries
{
  std::string                   StudyUID, SeriesUID, FrameOfReferenceUID, Modality;
  std::vector<CTSliceReference> Slices;
  std::array<double, 3>         Spacing{ { 0, 0, 0 } };
  std::string                   SliceThickness, PatientPosition;
};

SourceSeries
ReadSource(const CTImageType * image, const std::string & source)
{
  if (image == nullptr)
  {
    Fail(source + ": no volume");
  }
  const auto & d = image->GetMetaDataDictionary();
  SourceSeries s;
  s.StudyUID = Tag(d, "0020|000d");
  s.SeriesUID = Tag(d, "0020|000e");
  s.FrameOfReferenceUID = Tag(d, "0020|0052");
  s.Modality = Tag(d, "0008|0060");
  s.Slices = VolumeSliceReferences(d);
  s.SliceThickness = Tag(d, "0018|0050");
  s.PatientPosition = Tag(d, "0018|5100");
  for (unsigned a = 0; a < 3; ++a)
  {
    s.Spacing[a] = image->GetSpacing()[a];
  }
  const std::string nothing = "; no structured report written";
  if (s.StudyUID.empty() || s.SeriesUID.empty())
  {
    Fail(source +
         ": not a DICOM series (no Study and Series Instance UIDs); a structured report refers to the CT "
         "series it was computed on" +
         nothing);
  }
  if (s.Modality != "CT")
  {
    Fail(source + ": series " + s.SeriesUID + " is " +
         (s.Modality.empty() ? std::string("without a modality") : s.Modality) + ", not CT" + nothing);
  }
  if (s.FrameOfReferenceUID.empty())
  {
    Fail(source + ": series " + s.SeriesUID +
         " has no Frame of Reference UID (0020,0052), so the marks' coordinates could not be tied to it" + nothing);
  }
  if (s.Slices.empty())
  {
    Fail(source + ": the SOP Instance UIDs of the series' slices are not known" + nothing);
  }
  for (const auto & slice : s.Slices)
  {
    if (slice.SOPInstanceUID.empty() || slice.SOPClassUID.empty())
    {
      Fail(source + ": a slice of series " + s.SeriesUID + " has no SOP Class or Instance UID" + nothing);
    }
  }
  return s;
}

/** Patient, study and equipment attributes, the new series and the evidence. */
void
FillDocument(DSRDocument &                      document,
             const CTImageType *                image,
             const SourceSeries &               source,
             const CadStructuredReportOptions & options,
             const std::string &                seriesDescription,
             int                                seriesNumber,
             const std::string &                report)
{
  const auto & d = image->GetMetaDataDictionary();
  Check(document.createNewSeriesInStudy(source.StudyUID), report + ": the study instance UID");
  // Copied from the CT as they are; a value DCMTK finds invalid for its VR is left out rather than failing the run.
  const std::string charset = Tag(d, "0008|0005");
  if (!charset.empty())
  {
    document.setSpecificCharacterSet(charset, OFFalse);
  }
  document.setPatientName(Tag(d, "0010|0010"));
  document.setPatientID(Tag(d, "0010|0020"));
  document.setPatientBirthDate(Tag(d, "0010|0030"));
  document.setPatientSex(Tag(d, "0010|0040"));
  document.setIssuerOfPatientID(Tag(d, "0010|0021"));
  document.setStudyDate(Tag(d, "0008|0020"));
  document.setStudyTime(Tag(d, "0008|0030"));
  document.setStudyID(Tag(d, "0020|0010"));
  document.setAccessionNumber(Tag(d, "0008|0050"));
  document.setReferringPhysicianName(Tag(d, "0008|0090"));
  document.setStudyDescription(Tag(d, "0008|1030"));
  Check(document.setManufacturer(options.Manufacturer), report + ": Manufacturer");
  Check(document.setManufacturerModelName(options.ManufacturerModelName), report + ": Manufacturer's Model Name");
  Check(document.setDeviceSerialNumber(options.DeviceSerialNumber), report + ": Device Serial Number");
  Check(document.setSoftwareVersions(options.SoftwareVersions), report + ": Software Versions");
  Check(document.setSeriesDescription(seriesDescription), report + ": Series Description");
  Check(document.setSeriesNumber(std::to_string(seriesNumber)), report + ": Series Number");
  Check(document.setInstanceNumber("1"), report + ": Instance Number");
  for (const auto & slice : source.Slices)
  {
    Check(document.getCurrentRequestedProcedureEvidence().addItem(
            source.StudyUID, source.SeriesUID, slice.SOPClassUID, slice.SOPInstanceUID),
          report + ": the evidence");
  }
}

/** The series' geometry as acquisition context (Image Set Properties, Image Library Group). */
void
AddGeometry(TreeBuilder & tree, std::size_t parent, const SourceSeries & source, DSRTypes::E_RelationshipType relation)
{
  tree.Number(parent,
              relation,
              DSRCodedEntryValue("111026", "DCM", "Horizontal Pixel Spacing"),
              Decimal(source.Spacing[0], 6),
              Millimetre);
  tree.Number(parent,
              relation,
              DSRCodedEntryValue("111066", "DCM", "Vertical Pixel Spacing"),
              Decimal(source.Spacing[1], 6),
              Millimetre);
  tree.Number(parent,
              relation,
              DSRCodedEntryValue("112226", "DCM", "Spacing between slices"),
              Decimal(source.Spacing[2], 6),
              Millimetre);
  char *       end = nullptr;
  const double thickness = std::strtod(source.SliceThickness.c_str(), &end);
  if (!source.SliceThickness.empty() && end != nullptr && *end == '\0' && std::isfinite(thickness) && thickness > 0.0)
  {
    tree.Number(
      parent, relation, DSRCodedEntryValue("112225", "DCM", "Slice Thickness"), Decimal(thickness, 6), Millimetre);
  }
}

void
Save(DSRDocument & document, const std::string & file, const std::string & report)
{
  DcmFileFormat format;
  Check(document.write(*format.getDataset()), report + ": the document is not complete");
  AtomicFileWriter writer(file);
  {
    OutputWriteScope writing;
    Check(format.saveFile(writer.GetTemporaryPath().c_str(), EXS_LittleEndianExplicit), report + ": cannot write");
  }
  writer.Commit();
}

std::string
Rank(std::size_t n)
{
  return "polyp-cad mark " + std::to_string(n + 1);
}
} // namespace

std::vector<CadReportFinding>
CadReportFindings(const PolypCadResult & result)
{
  std::vector<CadReportFinding> findings;
  for (const std::size_t index : MarksByScore(result))
  {
    const PolypCadCandidate & c = result.Candidates[index];
    CadReportFinding          f;
    f.Id = static_cast<long>(c.Candidate.Id);
    for (unsigned a = 0; a < 3; ++a)
    {
      f.Position[a] = c.Candidate.Center[a];
    }
    f.DiameterMm = MarkDiameter(c);
    f.Score = c.Score;
    findings.push_back(f);
  }
  return findings;
}

void
CheckCadReportSource(const CTImageType * image, const std::string & source)
{
  ReadSource(image, source);
}

namespace {
/** The concept names both reports use. */
struct ReportConcepts
{
  DSRCodedEntryValue Name{ "111001", "DCM", "Algorithm Name" };
  DSRCodedEntryValue Version{ "111003", "DCM", "Algorithm Version" };
  DSRCodedEntryValue Parameters{ "111002", "DCM", "Algorithm Parameters" };
  DSRCodedEntryValue TrackingId{ "112039", "DCM", "Tracking Identifier" };
  DSRCodedEntryValue TrackingUid{ "112040", "DCM", "Tracking Unique Identifier" };
  DSRCodedEntryValue Certainty{ "111012", "DCM", "Certainty of Finding" };
  DSRCodedEntryValue Language{ "121049", "DCM", "Language of Content Item and Descendants" };
  DSRCodedEntryValue StudyUid{ "110180", "DCM", "Study Instance UID" };
  DSRCodedEntryValue SeriesUid{ "112002", "DCM", "Series Instance UID" };
  DSRCodedEntryValue FrameUid{ "112227", "DCM", "Frame of Reference UID" };
  DSRCodedEntryValue Modality{ "121139", "DCM", "Modality" };
  DSRCodedEntryValue Ct{ "CT", "DCM", "Computed Tomography" };
};

std::string
CertaintyOf(const CadReportFinding & f)
{
  return Decimal(100.0 * f.Score, 4);
}

std::string
DiameterOf(const CadReportFinding & f)
{
  return Decimal(std::round(f.DiameterMm * 100.0) / 100.0, 2);
}

/** The Colon CAD SR (TID 4120): image set properties, one Single Image Finding (TID 4127) per mark, the summaries
 * of detections and analyses. */
void
WriteColonCadReport(const CTImageType *                   image,
                    const SourceSeries &                  source,
                    const std::vector<CadReportFinding> & findings,
                    const std::vector<std::string> &      tracking,
                    const std::string &                   colonCadFile,
                    const CadStructuredReportOptions &    options,
                    CadStructuredReportFiles &            files)
{
  const ReportConcepts codes;
  const std::string    report = itksys::SystemTools::GetFilenameName(colonCadFile);
  DSRDocument          document(DSRTypes::DT_ColonCadSR);
  FillDocument(
    document, image, source, options, options.ColonCadSeriesDescription, options.ColonCadSeriesNumber, report);
  TreeBuilder       tree(document.getTree(), report);
  const std::size_t root = tree.Root(DSRCodedEntryValue("112220", "DCM", "Colon CAD Report"), "4120");
  tree.Code(root, DSRTypes::RT_hasConceptMod, codes.Language, EnglishUS);
  // Image Set Properties (TID 4122).
  const std::size_t set =
    tree.Container(root, DSRTypes::RT_contains, DSRCodedEntryValue("112224", "DCM", "Image Set Properties"));
  tree.Uid(set, DSRTypes::RT_contains, codes.FrameUid, source.FrameOfReferenceUID);
  tree.Uid(set, DSRTypes::RT_contains, codes.StudyUid, source.StudyUID);
  tree.Uid(set, DSRTypes::RT_contains, codes.SeriesUid, source.SeriesUID);
  tree.Code(set, DSRTypes::RT_contains, codes.Modality, codes.Ct);
  AddGeometry(tree, set, source, DSRTypes::RT_contains);
  const std::string & position = source.PatientPosition;
  if (position.size() >= 3 && (position.back() == 'S' || position.back() == 'P'))
  {
    tree.Code(set,
              DSRTypes::RT_contains,
              DSRCodedEntryValue("112228", "DCM", "Recumbent Patient Position with respect to gravity"),
              position.back() == 'S' ? DSRCodedEntryValue("40199007", "SCT", "Supine body position")
                                     : DSRCodedEntryValue("1240000", "SCT", "Prone body position"));
  }
  // CAD Processing and Findings Summary (TID 4121): one Single Image Finding (TID 4127) per mark.
  const std::size_t summary =
    tree.Code(root,
              DSRTypes::RT_contains,
              DSRCodedEntryValue("111017", "DCM", "CAD Processing and Findings Summary"),
              findings.empty() ? DSRCodedEntryValue("111241", "DCM", "All algorithms succeeded; without findings")
                               : DSRCodedEntryValue("111242", "DCM", "All algorithms succeeded; with findings"));
  for (std::size_t n = 0; n < findings.size(); ++n)
  {
    const CadReportFinding & f = findings[n];
    const std::size_t        finding = tree.Code(
      summary, DSRTypes::RT_inferredFrom, DSRCodedEntryValue("111059", "DCM", "Single Image Finding"), PolypOfColon);
    tree.Code(finding,
              DSRTypes::RT_hasConceptMod,
              DSRCodedEntryValue("111056", "DCM", "Rendering Intent"),
              DSRCodedEntryValue("111150", "DCM", "Presentation Required: Rendering device is expected to present"));
    tree.Text(finding, DSRTypes::RT_hasObsContext, codes.TrackingId, Rank(n));
    tree.Uid(finding, DSRTypes::RT_hasObsContext, codes.TrackingUid, tracking[n]);
    tree.Text(finding, DSRTypes::RT_hasObsContext, codes.Name, options.AlgorithmName);
    tree.Text(finding, DSRTypes::RT_hasObsContext, codes.Version, options.AlgorithmVersion);
    if (!options.AlgorithmParameters.empty())
    {
      tree.Text(finding, DSRTypes::RT_hasObsContext, codes.Parameters, options.AlgorithmParameters);
    }
    tree.Number(finding, DSRTypes::RT_hasProperties, codes.Certainty, CertaintyOf(f), Percent);
    tree.Point(finding,
               DSRTypes::RT_hasProperties,
               DSRCodedEntryValue("111010", "DCM", "Center"),
               f.Position,
               source.FrameOfReferenceUID);
    tree.Number(finding, DSRTypes::RT_hasProperties, Diameter, DiameterOf(f), Millimetre);
  }
  // Summary of Detections (the series analysed) and of Analyses (none attempted).
  const std::size_t detections = tree.Code(root,
                                           DSRTypes::RT_contains,
                                           DSRCodedEntryValue("111064", "DCM", "Summary of Detections"),
                                           DSRCodedEntryValue("111222", "DCM", "Succeeded"));
  const std::size_t successful =
    tree.Container(detections, DSRTypes::RT_inferredFrom, DSRCodedEntryValue("111063", "DCM", "Successful Detections"));
  const std::size_t performed = tree.Code(
    successful, DSRTypes::RT_contains, DSRCodedEntryValue("111022", "DCM", "Detection Performed"), PolypOfColon);
  tree.Text(performed, DSRTypes::RT_hasProperties, codes.Name, options.AlgorithmName);
  tree.Text(performed, DSRTypes::RT_hasProperties, codes.Version, options.AlgorithmVersion);
  tree.Uid(performed, DSRTypes::RT_hasProperties, codes.SeriesUid, source.SeriesUID);
  tree.Code(root,
            DSRTypes::RT_contains,
            DSRCodedEntryValue("111065", "DCM", "Summary of Analyses"),
            DSRCodedEntryValue("111225", "DCM", "Not Attempted"));
  Check(document.completeDocument(), report + ": completion flag");
  files.ColonCadSOPInstanceUID = SOPInstanceUID(document);
  Save(document, colonCadFile, report);
  files.ColonCadFile = colonCadFile;
}

/** The Imaging Measurement Report (TID 1500) in a Comprehensive 3D SR: the device observer, the image library of the
 * CT series, one Measurement Group (TID 1410) per mark. */
void
WriteMeasurementReport(const CTImageType *                   image,
                       const SourceSeries &                  source,
                       const std::vector<CadReportFinding> & findings,
                       const std::vector<std::string> &      tracking,
                       const std::string &                   measurementFile,
                       const CadStructuredReportOptions &    options,
                       CadStructuredReportFiles &            files)
{
  const ReportConcepts codes;
  const std::string    report = itksys::SystemTools::GetFilenameName(measurementFile);
  DSRDocument          document(DSRTypes::DT_Comprehensive3DSR);
  FillDocument(document,
               image,
               source,
               options,
               options.MeasurementReportSeriesDescription,
               options.MeasurementReportSeriesNumber,
               report);
  TreeBuilder       tree(document.getTree(), report);
  const std::size_t root = tree.Root(DSRCodedEntryValue("126000", "DCM", "Imaging Measurement Report"), "1500");
  tree.Code(root, DSRTypes::RT_hasConceptMod, codes.Language, EnglishUS);
  // Device observer context (TID 1001, TID 1004).
  tree.Code(root,
            DSRTypes::RT_hasObsContext,
            DSRCodedEntryValue("121005", "DCM", "Observer Type"),
            DSRCodedEntryValue("121007", "DCM", "Device"));
  tree.Uid(
    root, DSRTypes::RT_hasObsContext, DSRCodedEntryValue("121012", "DCM", "Device Observer UID"), DeviceUID(options));
  tree.Text(root,
            DSRTypes::RT_hasObsContext,
            DSRCodedEntryValue("121013", "DCM", "Device Observer Name"),
            options.ManufacturerModelName);
  tree.Text(root,
            DSRTypes::RT_hasObsContext,
            DSRCodedEntryValue("121014", "DCM", "Device Observer Manufacturer"),
            options.Manufacturer);
  tree.Text(root,
            DSRTypes::RT_hasObsContext,
            DSRCodedEntryValue("121015", "DCM", "Device Observer Model Name"),
            options.ManufacturerModelName);
  tree.Text(root,
            DSRTypes::RT_hasObsContext,
            DSRCodedEntryValue("121016", "DCM", "Device Observer Serial Number"),
            options.DeviceSerialNumber);
  tree.Code(root,
            DSRTypes::RT_hasConceptMod,
            DSRCodedEntryValue("121058", "DCM", "Procedure reported"),
            DSRCodedEntryValue("25045-6", "LN", "CT unspecified body region"));
  // Image Library (TID 1600): one group for the CT series, its descriptors, every instance.
  const std::size_t library =
    tree.Container(root, DSRTypes::RT_contains, DSRCodedEntryValue("111028", "DCM", "Image Library"));
  const std::size_t group =
    tree.Container(library, DSRTypes::RT_contains, DSRCodedEntryValue("126200", "DCM", "Image Library Group"));
  tree.Code(group, DSRTypes::RT_hasAcqContext, codes.Modality, codes.Ct);
  tree.Uid(group, DSRTypes::RT_hasAcqContext, codes.FrameUid, source.FrameOfReferenceUID);
  AddGeometry(tree, group, source, DSRTypes::RT_hasAcqContext);
  for (const auto & slice : source.Slices)
  {
    tree.Image(group, slice);
  }
  // Imaging Measurements: one Measurement Group (TID 1410) per mark.
  const std::size_t measurements =
    tree.Container(root, DSRTypes::RT_contains, DSRCodedEntryValue("126010", "DCM", "Imaging Measurements"));
  for (std::size_t n = 0; n < findings.size(); ++n)
  {
    const CadReportFinding & f = findings[n];
    const std::size_t        group =
      tree.Container(measurements, DSRTypes::RT_contains, DSRCodedEntryValue("125007", "DCM", "Measurement Group"));
    tree.Text(group, DSRTypes::RT_hasObsContext, codes.TrackingId, Rank(n));
    tree.Uid(group, DSRTypes::RT_hasObsContext, codes.TrackingUid, tracking[n]);
    tree.Code(group, DSRTypes::RT_contains, DSRCodedEntryValue("121071", "DCM", "Finding"), PolypOfColon);
    tree.Code(group,
              DSRTypes::RT_hasConceptMod,
              DSRCodedEntryValue("363698007", "SCT", "Finding Site"),
              DSRCodedEntryValue("71854001", "SCT", "Colon structure"));
    tree.Point(group,
               DSRTypes::RT_contains,
               DSRCodedEntryValue("111030", "DCM", "Image Region"),
               f.Position,
               source.FrameOfReferenceUID);
    tree.Number(group, DSRTypes::RT_contains, Diameter, DiameterOf(f), Millimetre);
    const std::size_t probability = tree.Number(group, DSRTypes::RT_contains, codes.Certainty, CertaintyOf(f), Percent);
    tree.Text(probability, DSRTypes::RT_hasConceptMod, codes.Name, options.AlgorithmName);
    tree.Text(probability, DSRTypes::RT_hasConceptMod, codes.Version, options.AlgorithmVersion);
  }
  Check(document.completeDocument(), report + ": completion flag");
  files.MeasurementReportSOPInstanceUID = SOPInstanceUID(document);
  Save(document, measurementFile, report);
  files.MeasurementReportFile = measurementFile;
}
} // namespace

CadStructuredReportFiles
WriteCadStructuredReports(const CTImageType *                   image,
                          const std::vector<CadReportFinding> & findings,
                          const std::string &                   colonCadFile,
                          const std::string &                   measurementFile,
                          const CadStructuredReportOptions &    given)
{
  QuietDcmtk();
  const SourceSeries         source = ReadSource(image, "the CT volume");
  CadStructuredReportOptions options = given;
  if (options.SoftwareVersions.empty())
  {
    options.SoftwareVersions = LOC_MODULE_VERSION;
  }
  if (options.AlgorithmVersion.empty())
  {
    options.AlgorithmVersion = LOC_MODULE_VERSION;
  }
  for (const auto & f : findings)
  {
    if (!(std::isfinite(f.Score) && f.Score >= 0.0 && f.Score <= 1.0))
    {
      Fail("mark " + std::to_string(f.Id) + ": score " + std::to_string(f.Score) +
           " is not a probability in [0, 1]; the Certainty of Finding is a percentage");
    }
  }
  std::vector<std::string> tracking;
  for (std::size_t n = 0; n < findings.size(); ++n)
  {
    tracking.push_back(NewUID());
  }
  CadStructuredReportFiles files;
  WriteColonCadReport(image, source, findings, tracking, colonCadFile, options, files);
  WriteMeasurementReport(image, source, findings, tracking, measurementFile, options, files);
  return files;
}

namespace {
struct ConceptCode
{
  std::string Value, Scheme, Meaning;
  bool
  Is(const char * value, const char * scheme) const
  {
    return Value == value && Scheme == scheme;
  }
};

std::string
Text(DcmItem & item, const DcmTagKey & key)
{
  OFString value;
  item.findAndGetOFStringArray(key, value);
  return TrimDicomValue(value.c_str());
}

ConceptCode
FirstCode(DcmItem & item, const DcmTagKey & sequence)
{
  ConceptCode code;
  DcmItem *   entry = nullptr;
  if (item.findAndGetSequenceItem(sequence, entry, 0).good() && entry != nullptr)
  {
    code.Value = Text(*entry, DCM_CodeValue);
    code.Scheme = Text(*entry, DCM_CodingSchemeDesignator);
    code.Meaning = Text(*entry, DCM_CodeMeaning);
  }
  return code;
}

double
MeasuredValue(DcmItem & item, std::string & unit)
{
  DcmItem * value = nullptr;
  if (item.findAndGetSequenceItem(DCM_MeasuredValueSequence, value, 0).bad() || value == nullptr)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  unit = FirstCode(*value, DCM_MeasurementUnitsCodeSequence).Value;
  Float64 number = 0.0;
  if (value->findAndGetFloat64(DCM_NumericValue, number).bad())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return number;
}

void
Walk(DcmItem & parent, CadReportContents & contents, CadReportReadFinding * finding)
{
  DcmSequenceOfItems * children = nullptr;
  if (parent.findAndGetSequence(DCM_ContentSequence, children).bad() || children == nullptr)
  {
    return;
  }
  for (unsigned long k = 0; k < children->card(); ++k)
  {
    DcmItem *         item = children->getItem(k);
    const std::string type = Text(*item, DCM_ValueType);
    const ConceptCode concept = FirstCode(*item, DCM_ConceptNameCodeSequence);
    const bool single = type == "CODE" && concept.Is("111059", "DCM");
    const bool group = type == "CONTAINER" && concept.Is("125007", "DCM");
    if (single || group)
    {
      CadReportReadFinding next;
      next.Kind = single ? "Single Image Finding" : "Measurement Group";
      if (single)
      {
        const ConceptCode value = FirstCode(*item, DCM_ConceptCodeSequence);
        next.FindingCode = value.Value;
        next.FindingScheme = value.Scheme;
        next.FindingMeaning = value.Meaning;
      }
      Walk(*item, contents, &next);
      contents.Findings.push_back(next);
      continue;
    }
    if (type == "UIDREF" && concept.Is("112227", "DCM") && contents.FrameOfReferenceUID.empty())
    {
      contents.FrameOfReferenceUID = Text(*item, DCM_UID);
    }
    if (type == "IMAGE")
    {
      DcmItem * reference = nullptr;
      if (item->findAndGetSequenceItem(DCM_ReferencedSOPSequence, reference, 0).good() && reference != nullptr)
      {
        contents.ImageReferences.push_back(Text(*reference, DCM_ReferencedSOPInstanceUID));
      }
    }
    if (finding != nullptr)
    {
      if (type == "SCOORD3D" && Text(*item, DCM_GraphicType) == "POINT" && !finding->HasPoint)
      {
        Float32 xyz[3];
        bool    ok = true;
        for (unsigned long a = 0; a < 3; ++a)
        {
          ok = ok && item->findAndGetFloat32(DCM_GraphicData, xyz[a], a).good();
        }
        if (ok)
        {
          finding->HasPoint = true;
          finding->Point = { { xyz[0], xyz[1], xyz[2] } };
          finding->FrameOfReferenceUID = Text(*item, DCM_ReferencedFrameOfReferenceUID);
        }
      }
      else if (type == "NUM")
      {
        std::string  unit;
        const double value = MeasuredValue(*item, unit);
        if (concept.Is("81827009", "SCT") && std::isnan(finding->DiameterMm))
        {
          finding->DiameterMm = unit == "mm"   ? value
                                : unit == "cm" ? 10.0 * value
                                : unit == "um" ? value / 1000.0
                                               : value;
        }
        else if (concept.Is("111012", "DCM") && std::isnan(finding->CertaintyPercent))
        {
          finding->CertaintyPercent = value;
        }
      }
      else if (type == "TEXT" && concept.Is("112039", "DCM"))
      {
        finding->TrackingIdentifier = Text(*item, DCM_TextValue);
      }
      else if (type == "UIDREF" && concept.Is("112040", "DCM"))
      {
        finding->TrackingUID = Text(*item, DCM_UID);
      }
      else if (type == "CODE" && concept.Is("121071", "DCM") && finding->FindingCode.empty())
      {
        const ConceptCode value = FirstCode(*item, DCM_ConceptCodeSequence);
        finding->FindingCode = value.Value;
        finding->FindingScheme = value.Scheme;
        finding->FindingMeaning = value.Meaning;
      }
    }
    Walk(*item, contents, finding);
  }
}
} // namespace

CadReportContents
ReadCadStructuredReport(const std::string & file)
{
  QuietDcmtk();
  DcmFileFormat format;
  const auto    status = format.loadFile(file.c_str());
  if (status.bad())
  {
    Fail(file + ": not a DICOM file DCMTK can read (" + status.text() + ")");
  }
  DcmDataset &      data = *format.getDataset();
  CadReportContents contents;
  contents.SOPClassUID = Text(data, DCM_SOPClassUID);
  contents.SOPInstanceUID = Text(data, DCM_SOPInstanceUID);
  contents.StudyInstanceUID = Text(data, DCM_StudyInstanceUID);
  contents.SeriesInstanceUID = Text(data, DCM_SeriesInstanceUID);
  contents.SeriesDescription = Text(data, DCM_SeriesDescription);
  contents.Modality = Text(data, DCM_Modality);
  contents.Manufacturer = Text(data, DCM_Manufacturer);
  contents.ManufacturerModelName = Text(data, DCM_ManufacturerModelName);
  contents.SoftwareVersions = Text(data, DCM_SoftwareVersions);
  if (contents.SOPClassUID.rfind("1.2.840.10008.5.1.4.1.1.88.", 0) != 0 || Text(data, DCM_ValueType) != "CONTAINER")
  {
    Fail(file + ": not a DICOM structured report (SOP Class " +
         (contents.SOPClassUID.empty() ? std::string("none") : contents.SOPClassUID) + ")");
  }
  contents.Title = FirstCode(data, DCM_ConceptNameCodeSequence).Meaning;
  DcmItem * templ = nullptr;
  if (data.findAndGetSequenceItem(DCM_ContentTemplateSequence, templ, 0).good() && templ != nullptr)
  {
    contents.TemplateIdentifier = Text(*templ, DCM_TemplateIdentifier);
  }
  DcmSequenceOfItems * evidence = nullptr;
  if (data.findAndGetSequence(DCM_CurrentRequestedProcedureEvidenceSequence, evidence).good() && evidence != nullptr)
  {
    for (unsigned long s = 0; s < evidence->card(); ++s)
    {
      DcmSequenceOfItems * series = nullptr;
      if (evidence->getItem(s)->findAndGetSequence(DCM_ReferencedSeriesSequence, series).bad() || series == nullptr)
      {
        continue;
      }
      for (unsigned long r = 0; r < series->card(); ++r)
      {
        DcmSequenceOfItems * instances = nullptr;
        if (series->getItem(r)->findAndGetSequence(DCM_ReferencedSOPSequence, instances).bad() || instances == nullptr)
        {
          continue;
        }
        for (unsigned long i = 0; i < instances->card(); ++i)
        {
          contents.EvidenceInstances.push_back(Text(*instances->getItem(i), DCM_ReferencedSOPInstanceUID));
        }
      }
    }
  }
  Walk(data, contents, nullptr);
  return contents;
}

} // end namespace Report
} // end namespace LinesOfCurvature
} // end namespace itk

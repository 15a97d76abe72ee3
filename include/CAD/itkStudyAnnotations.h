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
#ifndef itkStudyAnnotations_h
#define itkStudyAnnotations_h

#include "LinesOfCurvatureCADExport.h"
#include "itkImage.h"
#include "itkJsonValue.h"
#include "itkPolypStudy.h"

#include <ostream>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Study {

/** \file
 * A study's annotations: the polyps a radiologist found on one scan (one CT series), each a centre and a size,
 * as a site writes them for its own cases (README, "Training on your own cases").  Two forms, one file per scan:
 *
 * annotations.csv -- a frame line, a header, one polyp a line (blank lines and other '#' lines are skipped):
 * \code
 * # frame: LPS
 * id,x,y,z,diameter_mm,shape
 * 1,-41.5,112.0,-803.25,8.5,sessile
 * 2,60.0,95.5,-911.0,12,pedunculated
 * \endcode
 * The header names the columns x, y, z and diameter_mm in any order; id (a positive whole number, unique in the
 * file; the row's rank when the column is absent) and shape (free text) are optional; other columns are ignored.
 * Fields are not quoted: a field holds no comma.  A header with no rows is a scan without polyps.
 *
 * annotations.json:
 * \code
 * {"frame": "LPS", "polyps": [{"id": 1, "centre": [-41.5, 112.0, -803.25], "diameter_mm": 8.5, "shape": "sessile"}]}
 * \endcode
 * with "id" and "shape" optional, other members ignored, and "polyps": [] for a scan without polyps.
 *
 * The frame must be declared: "LPS" is the DICOM patient coordinate system (mm; x towards the patient's left,
 * y posterior, z superior; ImagePositionPatient is given in it, and so is every volume the module reads);
 * "RAS" (x right, y anterior, z superior: 3D Slicer's world coordinates) is converted to LPS by negating x and
 * y.  Any other name is refused.  diameter_mm is the polyp's largest diameter, 1..100 mm.
 *
 * Every problem is an itk::ExceptionObject with a one-line message naming the file, the row ("line N" of the
 * CSV file, "polyps[i]" of the JSON one, with the polyp's id once known) and the cause. */

/** The frames an annotation file may declare. */
enum class AnnotationFrame
{
  LPS, ///< DICOM patient coordinates, as read
  RAS  ///< x and y negated on reading
};

/** Polyp sizes accepted (largest diameter, mm): below the first is a size in another unit, above the second
 * is not a polyp. */
constexpr double MinimumAnnotatedDiameter = 1.0;
constexpr double MaximumAnnotatedDiameter = 100.0;

/** A polyp's centre lies on the colon wall: within its radius and this margin (mm) there is lumen air, below this
 * value (HU). */
constexpr double AnnotationAirMargin = 5.0;
constexpr double AnnotationAirHU = -700.0;

/** Parses an annotations.csv text (`sourceName` names it in messages).  With `image`, every centre is checked
 * against the scan: it must lie within the volume (PointLiesInScan); one outside whose x and y negated lie
 * inside is reported as a frame mix-up.  Without `image`, only the file itself is checked.  With `image` and
 * `log`, a centre with no air within its radius and AnnotationAirMargin is noted on `log` (one line; not an
 * error: a polyp under tagged fluid has none), the sign of a position from another series or a mixed-up frame.  Centres
 * are returned in LPS mm; the result has no grid (HasGrid false). */
LinesOfCurvatureCAD_EXPORT ScanTruth
ParseAnnotationsCsv(const std::string &     text,
                    const std::string &     sourceName,
                    const Image<float, 3> * image = nullptr,
                    std::ostream *          log = nullptr);

/** The same for a parsed annotations.json document. */
LinesOfCurvatureCAD_EXPORT ScanTruth
ParseAnnotationsJson(const JsonValue &       json,
                     const std::string &     sourceName,
                     const Image<float, 3> * image = nullptr,
                     std::ostream *          log = nullptr);

/** Reads annotations.csv or annotations.json (told apart by the name's extension, .csv or .json).  A UTF-8 byte
 * order mark (as spreadsheets write) is skipped.  `image` and `log` as for ParseAnnotationsCsv. */
LinesOfCurvatureCAD_EXPORT ScanTruth
ReadAnnotations(const std::string & fileName, const Image<float, 3> * image = nullptr, std::ostream * log = nullptr);

/** Where a scan's truth comes from. */
enum class ScanTruthSource
{
  TruthJson,       ///< truth.json, as polyp-cad phantom writes it (ReadScanTruth)
  AnnotationsCsv,  ///< annotations.csv
  AnnotationsJson, ///< annotations.json
};

/** A scan of a study cohort: a sub-folder of the cohort holding a volume and one truth file. */
struct StudyCohortScan
{
  std::string     Name;   ///< the sub-folder's name
  std::string     Folder; ///< its path
  std::string     Volume; ///< dicom/ (a folder of one series) or volume.nrrd, volume.nii.gz, volume.mha
  std::string     TruthFile;
  ScanTruthSource Source{ ScanTruthSource::TruthJson };
};

/** The scans of a cohort folder, by name: every sub-folder (those whose name starts with '.' aside) holding
 * truth.json, annotations.csv or annotations.json.  Throws (one line) when the folder does not exist, holds no
 * scan, or a sub-folder holds more than one truth file, a truth file but no volume, or a volume but no truth
 * file (a scan without polyps needs an annotations file listing none). */
LinesOfCurvatureCAD_EXPORT std::vector<StudyCohortScan>
                           ListStudyCohort(const std::string & folder);

/** The scan's truth in LPS mm.  Without `image` only the file is checked; with it, the truth is checked against
 * the scan too (CheckTruthMatchesScan for truth.json, the checks of ParseAnnotationsCsv for annotations).  Notes (one
 * line each) go to `log` when given. */
LinesOfCurvatureCAD_EXPORT ScanTruth
LoadScanTruth(const StudyCohortScan & scan, const Image<float, 3> * image = nullptr, std::ostream * log = nullptr);

/** What a model trained on the scan records of it: {"name"}, with the generator, seed, stratum and generator
 * version of a truth.json that names them, or the annotations file's name ("annotations": "annotations.csv"). */
LinesOfCurvatureCAD_EXPORT JsonValue
StudyScanProvenance(const StudyCohortScan & scan);

/** Whether the LPS point `centre` (mm) lies within the volume: its continuous index, through the image's origin,
 * spacing and direction cosines, within [first - 0.5, first + size - 0.5] along every axis of the largest possible
 * region (the voxels' extent). */
LinesOfCurvatureCAD_EXPORT bool
PointLiesInScan(const std::array<double, 3> & centre, const Image<float, 3> * image);

} // end namespace Study
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

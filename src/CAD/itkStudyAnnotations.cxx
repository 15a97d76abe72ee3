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
#include "itkStudyAnnotations.h"
#include "itkCsvTable.h"
#include "itkMacro.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Study {

namespace {
namespace fs = std::filesystem;

/** One annotated polyp with where it was found in its file ("annotations.csv: line 4 (polyp 2)"). */
struct AnnotatedPolyp
{
  std::string Where;
  std::string Location; ///< the row alone: "line 4", "polyps[1]"
  TruthPolyp  Polyp;    ///< centre as written (frame not applied yet)
};

std::string
Trimmed(const std::string & s)
{
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos)
  {
    return std::string();
  }
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string
Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string
WithoutByteOrderMark(const std::string & text)
{
  return text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text;
}

std::string
ReadText(const std::string & fileName)
{
  std::ifstream in(fileName, std::ios::binary);
  if (!in)
  {
    itkGenericExceptionMacro(<< fileName << ": cannot open (" << std::strerror(errno) << ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

AnnotationFrame
ParseFrameName(const std::string & name, const std::string & context)
{
  const std::string n = Lower(Trimmed(name));
  if (n == "lps")
  {
    return AnnotationFrame::LPS;
  }
  if (n == "ras")
  {
    return AnnotationFrame::RAS;
  }
  itkGenericExceptionMacro(<< context << ": unknown frame '" << Trimmed(name)
                           << "' (LPS: DICOM patient coordinates in mm; RAS: converted; positions in voxels or "
                              "slice numbers must be converted to LPS mm first)");
}

/** A polyp id: a positive whole number (converting anything else to long is undefined). */
long
WholeId(double id, const std::string & where)
{
  if (!(id >= 1.0 && id <= 1e9) || id != std::floor(id))
  {
    itkGenericExceptionMacro(<< where << ": id " << id << " is not a positive whole number");
  }
  return static_cast<long>(id);
}

void
CheckDiameter(double d, const std::string & where)
{
  if (!(d > 0.0))
  {
    itkGenericExceptionMacro(<< where << ": diameter_mm " << d << " is not a size (it must be above 0 mm)");
  }
  if (d < MinimumAnnotatedDiameter)
  {
    itkGenericExceptionMacro(<< where << ": diameter_mm " << d << " is below " << MinimumAnnotatedDiameter
                             << " mm: sizes are in mm (a size in cm times 10)");
  }
  if (d > MaximumAnnotatedDiameter)
  {
    itkGenericExceptionMacro(<< where << ": diameter_mm " << d << " is above " << MaximumAnnotatedDiameter
                             << " mm: not a polyp's size in mm");
  }
}

/** Shapes go into the study's labelled CSV: no field separators, quotes or control characters. */
void
CheckShape(const std::string & shape, const std::string & where)
{
  for (const char c : shape)
  {
    if (c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20)
    {
      itkGenericExceptionMacro(<< where << ": shape \"" << shape << "\" holds a comma, a quote or a control character");
    }
  }
}

std::string
PointText(const std::array<double, 3> & p)
{
  std::ostringstream out;
  out.precision(10); // as written in the file, as a rule
  out << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return out.str();
}

/** The LPS extent of the volume's voxels along each axis, as "x a..b, y c..d, z e..f mm". */
std::string
BoundsText(const Image<float, 3> * image)
{
  const auto            region = image->GetLargestPossibleRegion();
  std::array<double, 3> low{
    { std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max() }
  };
  std::array<double, 3> high{ { -low[0], -low[1], -low[2] } };
  for (unsigned int corner = 0; corner < 8; ++corner)
  {
    ContinuousIndex<double, 3> index;
    for (unsigned int a = 0; a < 3; ++a)
    {
      index[a] = static_cast<double>(region.GetIndex(a)) +
                 (((corner >> a) & 1u) ? static_cast<double>(region.GetSize(a)) - 0.5 : -0.5);
    }
    Image<float, 3>::PointType point;
    image->TransformContinuousIndexToPhysicalPoint(index, point);
    for (unsigned int a = 0; a < 3; ++a)
    {
      low[a] = std::min(low[a], point[a]);
      high[a] = std::max(high[a], point[a]);
    }
  }
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << "x " << low[0] << ".." << high[0] << ", y " << low[1] << ".." << high[1] << ", z " << low[2] << ".." << high[2]
      << " mm";
  return out.str();
}

/** Whether a voxel within `radius` mm of `centre` (LPS mm) holds air (below AnnotationAirHU). */
bool
AirWithin(const std::array<double, 3> & centre, double radius, const Image<float, 3> * image)
{
  Image<float, 3>::PointType point;
  for (unsigned int a = 0; a < 3; ++a)
  {
    point[a] = centre[a];
  }
  ContinuousIndex<double, 3> middle;
  image->TransformPhysicalPointToContinuousIndex(point, middle);
  // The direction cosines are orthonormal: the ball is, in index space, an ellipsoid of half-axes radius / spacing.
  const auto                 region = image->GetBufferedRegion();
  Image<float, 3>::IndexType low, high;
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double reach = radius / image->GetSpacing()[a];
    low[a] = std::max<IndexValueType>(region.GetIndex(a), static_cast<IndexValueType>(std::floor(middle[a] - reach)));
    high[a] = std::min<IndexValueType>(region.GetIndex(a) + static_cast<IndexValueType>(region.GetSize(a)) - 1,
                                       static_cast<IndexValueType>(std::ceil(middle[a] + reach)));
  }
  Image<float, 3>::IndexType index;
  for (index[2] = low[2]; index[2] <= high[2]; ++index[2])
  {
    for (index[1] = low[1]; index[1] <= high[1]; ++index[1])
    {
      for (index[0] = low[0]; index[0] <= high[0]; ++index[0])
      {
        if (image->GetPixel(index) >= AnnotationAirHU)
        {
          continue;
        }
        Image<float, 3>::PointType voxel;
        image->TransformIndexToPhysicalPoint(index, voxel);
        if (voxel.EuclideanDistanceTo(point) <= radius)
        {
          return true;
        }
      }
    }
  }
  return false;
}

/** Applies the frame, checks the ids and (with an image) the centres against the scan. */
ScanTruth
FinishAnnotations(const std::vector<AnnotatedPolyp> & polyps,
                  AnnotationFrame                     frame,
                  const Image<float, 3> *             image,
                  std::ostream *                      log)
{
  ScanTruth                   truth;
  std::map<long, std::string> seen;
  for (const auto & a : polyps)
  {
    const auto first = seen.emplace(a.Polyp.Id, a.Location);
    if (!first.second)
    {
      itkGenericExceptionMacro(<< a.Where << ": id " << a.Polyp.Id << " is given twice (first at "
                               << first.first->second << ")");
    }
  }
  for (const auto & a : polyps)
  {
    TruthPolyp                  p = a.Polyp;
    const std::array<double, 3> written = p.Centre;
    if (frame == AnnotationFrame::RAS)
    {
      p.Centre = { { -written[0], -written[1], written[2] } };
    }
    if (image != nullptr && !PointLiesInScan(p.Centre, image))
    {
      const std::array<double, 3> negated{ { -p.Centre[0], -p.Centre[1], p.Centre[2] } };
      const bool                  negatedInside = PointLiesInScan(negated, image);
      if (frame == AnnotationFrame::LPS && negatedInside)
      {
        itkGenericExceptionMacro(<< a.Where << ": centre " << PointText(written)
                                 << " mm lies outside the scan; negated x and y (RAS) it would lie inside: "
                                    "annotations must be LPS (or declare the frame RAS)");
      }
      if (frame == AnnotationFrame::RAS && negatedInside)
      {
        itkGenericExceptionMacro(<< a.Where << ": centre " << PointText(written) << " mm RAS, " << PointText(p.Centre)
                                 << " mm LPS, lies outside the scan; as written (LPS) it would lie inside: the file "
                                    "declares the frame RAS, are its coordinates LPS?");
      }
      itkGenericExceptionMacro(<< a.Where << ": centre " << PointText(written) << " mm"
                               << (frame == AnnotationFrame::RAS ? " RAS" : "") << " lies outside the scan (LPS "
                               << BoundsText(image) << ")");
    }
    const double reach = 0.5 * p.Diameter + AnnotationAirMargin;
    if (image != nullptr && log != nullptr && !AirWithin(p.Centre, reach, image))
    {
      *log << a.Where << ": note: no air (below " << AnnotationAirHU << " HU) within " << reach
           << " mm of the centre: is it this series' polyp (supine or prone), in this frame? (a polyp under tagged "
              "fluid aside)"
           << std::endl;
    }
    truth.Polyps.push_back(p);
  }
  return truth;
}

bool
IsFrameLine(const std::string & comment, std::string & value)
{
  // comment: the text after '#'; "frame: NAME" or "frame = NAME", any case.
  const std::string c = Trimmed(comment);
  if (Lower(c.substr(0, 5)) != "frame")
  {
    return false;
  }
  const std::string rest = Trimmed(c.substr(5));
  if (rest.empty() || (rest[0] != ':' && rest[0] != '='))
  {
    return false;
  }
  value = rest.substr(1);
  return true;
}
} // namespace

bool
PointLiesInScan(const std::array<double, 3> & centre, const Image<float, 3> * image)
{
  Image<float, 3>::PointType point;
  for (unsigned int a = 0; a < 3; ++a)
  {
    point[a] = centre[a];
  }
  // index = D^-1 (p - origin) / spacing, D the direction cosines (ITK's transform, whatever the orientation).
  ContinuousIndex<double, 3> index;
  image->TransformPhysicalPointToContinuousIndex(point, index);
  const auto region = image->GetLargestPossibleRegion();
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double first = static_cast<double>(region.GetIndex(a));
    if (!(index[a] >= first - 0.5 && index[a] <= first + static_cast<double>(region.GetSize(a)) - 0.5))
    {
      return false;
    }
  }
  return true;
}

ScanTruth
ParseAnnotationsCsv(const std::string &     text,
                    const std::string &     sourceName,
                    const Image<float, 3> * image,
                    std::ostream *          log)
{
  // The '#' lines: the frame declaration (before the header) and comments.  They are blanked, so that the table's
  // line numbers stay those of the file.
  std::istringstream in(WithoutByteOrderMark(text));
  std::string        line, table;
  std::size_t        lineNumber = 0, frameLine = 0, headerLine = 0;
  AnnotationFrame    frame = AnnotationFrame::LPS;
  while (std::getline(in, line))
  {
    ++lineNumber;
    const std::string t = Trimmed(line);
    std::string       value;
    if (!t.empty() && t[0] == '#')
    {
      if (IsFrameLine(t.substr(1), value))
      {
        const std::string where = sourceName + ":" + std::to_string(lineNumber);
        if (headerLine != 0)
        {
          itkGenericExceptionMacro(<< where << ": the frame is declared after the header (line " << headerLine
                                   << "): declare it once, before the header");
        }
        if (frameLine != 0)
        {
          itkGenericExceptionMacro(<< where << ": the frame is declared twice (first on line " << frameLine << ")");
        }
        frame = ParseFrameName(value, where);
        frameLine = lineNumber;
      }
      table += "\n";
      continue;
    }
    if (!t.empty() && headerLine == 0)
    {
      headerLine = lineNumber;
    }
    table += line + "\n";
  }
  if (headerLine == 0)
  {
    itkGenericExceptionMacro(<< sourceName
                             << ": no header (expected '# frame: LPS', then a header naming x,y,z,diameter_mm)");
  }
  if (frameLine == 0)
  {
    itkGenericExceptionMacro(<< sourceName
                             << ": no frame declared: the first line must be '# frame: LPS' (DICOM patient "
                                "coordinates, mm) or '# frame: RAS' (converted to LPS)");
  }
  const CsvTable csv = ParseCsvTable(table, sourceName);
  auto           column = [&](const char * name) -> long {
    const auto c = std::find(csv.Columns.begin(), csv.Columns.end(), name);
    return c == csv.Columns.end() ? -1 : static_cast<long>(c - csv.Columns.begin());
  };
  const std::string header = sourceName + ":" + std::to_string(headerLine);
  if (column("frame") >= 0)
  {
    itkGenericExceptionMacro(<< header
                             << ": a 'frame' column is not read: declare the frame once, on a "
                                "'# frame: LPS' line before the header");
  }
  const long x = column("x"), y = column("y"), z = column("z"), diameter = column("diameter_mm");
  const long id = column("id"), shape = column("shape");
  if (x < 0 || y < 0 || z < 0 || diameter < 0)
  {
    std::string names;
    for (const auto & c : csv.Columns)
    {
      names += (names.empty() ? "" : ",") + c;
    }
    itkGenericExceptionMacro(<< header << ": the header must name the columns x, y, z and diameter_mm (it names "
                             << names << ")");
  }
  std::vector<AnnotatedPolyp> polyps;
  for (std::size_t r = 0; r < csv.Rows.size(); ++r)
  {
    const auto &   row = csv.Rows[r];
    AnnotatedPolyp a;
    a.Location = "line " + std::to_string(csv.Lines[r]);
    a.Where = sourceName + ": " + a.Location;
    a.Polyp.Id = static_cast<long>(r + 1);
    if (id >= 0)
    {
      if (row[id].empty())
      {
        itkGenericExceptionMacro(<< a.Where << ": id is missing");
      }
      a.Polyp.Id = WholeId(ParseCsvNumber(row[id], a.Where + ": id"), a.Where);
    }
    a.Where += " (polyp " + std::to_string(a.Polyp.Id) + ")";
    const long axes[3] = { x, y, z };
    for (unsigned int k = 0; k < 3; ++k)
    {
      const std::string & field = row[axes[k]];
      const char          name[2] = { "xyz"[k], '\0' };
      if (field.empty())
      {
        itkGenericExceptionMacro(<< a.Where << ": coordinate " << name << " is missing");
      }
      a.Polyp.Centre[k] = ParseCsvNumber(field, a.Where + ": " + name);
    }
    if (row[diameter].empty())
    {
      itkGenericExceptionMacro(<< a.Where << ": diameter_mm is missing (the polyp's largest diameter in mm)");
    }
    a.Polyp.Diameter = ParseCsvNumber(row[diameter], a.Where + ": diameter_mm");
    CheckDiameter(a.Polyp.Diameter, a.Where);
    if (shape >= 0)
    {
      a.Polyp.Shape = row[shape];
      CheckShape(a.Polyp.Shape, a.Where);
    }
    polyps.push_back(a);
  }
  return FinishAnnotations(polyps, frame, image, log);
}

ScanTruth
ParseAnnotationsJson(const JsonValue &       json,
                     const std::string &     sourceName,
                     const Image<float, 3> * image,
                     std::ostream *          log)
{
  if (!json.IsObject())
  {
    itkGenericExceptionMacro(<< sourceName << ": expected an object {\"frame\": \"LPS\", \"polyps\": [...]}");
  }
  if (!json.Has("frame"))
  {
    itkGenericExceptionMacro(<< sourceName
                             << ": no frame declared: add \"frame\": \"LPS\" (DICOM patient coordinates, mm) or "
                                "\"frame\": \"RAS\" (converted to LPS)");
  }
  const AnnotationFrame frame =
    ParseFrameName(json.Get("frame", sourceName).AsString(sourceName + ": frame"), sourceName + ": frame");
  if (!json.Has("polyps"))
  {
    itkGenericExceptionMacro(<< sourceName << ": no \"polyps\" list (\"polyps\": [] for a scan without polyps)");
  }
  const auto &                list = json.Get("polyps", sourceName).AsArray(sourceName + ": polyps");
  std::vector<AnnotatedPolyp> polyps;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const JsonValue & entry = list[i];
    AnnotatedPolyp    a;
    a.Location = "polyps[" + std::to_string(i) + "]";
    a.Where = sourceName + ": " + a.Location;
    if (!entry.IsObject())
    {
      itkGenericExceptionMacro(<< a.Where << ": expected an object {\"centre\": [x, y, z], \"diameter_mm\": d}");
    }
    a.Polyp.Id = static_cast<long>(i + 1);
    if (entry.Has("id"))
    {
      a.Polyp.Id = WholeId(entry.Get("id", a.Where).AsNumber(a.Where + ": id"), a.Where);
    }
    a.Where += " (polyp " + std::to_string(a.Polyp.Id) + ")";
    if (!entry.Has("centre"))
    {
      itkGenericExceptionMacro(<< a.Where << ": centre is missing ([x, y, z] in mm)");
    }
    const auto & centre = entry.Get("centre", a.Where).AsArray(a.Where + ": centre");
    if (centre.size() != 3)
    {
      itkGenericExceptionMacro(<< a.Where << ": centre holds " << centre.size()
                               << (centre.size() == 1 ? " number" : " numbers") << ", expected 3 (x, y, z)");
    }
    for (unsigned int k = 0; k < 3; ++k)
    {
      a.Polyp.Centre[k] = centre[k].AsNumber(a.Where + ": centre " + std::string(1, "xyz"[k]));
    }
    if (!entry.Has("diameter_mm"))
    {
      itkGenericExceptionMacro(<< a.Where << ": diameter_mm is missing (the polyp's largest diameter in mm)");
    }
    a.Polyp.Diameter = entry.Get("diameter_mm", a.Where).AsNumber(a.Where + ": diameter_mm");
    CheckDiameter(a.Polyp.Diameter, a.Where);
    if (entry.Has("shape"))
    {
      a.Polyp.Shape = entry.Get("shape", a.Where).AsString(a.Where + ": shape");
      CheckShape(a.Polyp.Shape, a.Where);
    }
    polyps.push_back(a);
  }
  return FinishAnnotations(polyps, frame, image, log);
}

ScanTruth
ReadAnnotations(const std::string & fileName, const Image<float, 3> * image, std::ostream * log)
{
  const std::string extension = Lower(fs::path(fileName).extension().string());
  if (extension != ".csv" && extension != ".json")
  {
    itkGenericExceptionMacro(<< fileName << ": not an annotations file (annotations.csv or annotations.json)");
  }
  const std::string text = WithoutByteOrderMark(ReadText(fileName));
  return extension == ".csv" ? ParseAnnotationsCsv(text, fileName, image, log)
                             : ParseAnnotationsJson(ParseJson(text, fileName), fileName, image, log);
}

std::vector<StudyCohortScan>
ListStudyCohort(const std::string & folder)
{
  std::error_code error;
  if (!fs::is_directory(folder, error))
  {
    itkGenericExceptionMacro(<< folder << ": no such cohort folder");
  }
  std::vector<StudyCohortScan> scans;
  for (const auto & entry : fs::directory_iterator(folder, error))
  {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.empty() || name[0] == '.')
    {
      continue;
    }
    StudyCohortScan scan;
    scan.Name = name;
    scan.Folder = entry.path().string();
    std::vector<std::string>                       truthFiles;
    const std::pair<const char *, ScanTruthSource> sources[] = { { "truth.json", ScanTruthSource::TruthJson },
                                                                 { "annotations.csv", ScanTruthSource::AnnotationsCsv },
                                                                 { "annotations.json",
                                                                   ScanTruthSource::AnnotationsJson } };
    for (const auto & source : sources)
    {
      if (fs::exists(entry.path() / source.first))
      {
        truthFiles.emplace_back(source.first);
        scan.TruthFile = (entry.path() / source.first).string();
        scan.Source = source.second;
      }
    }
    for (const char * volume : { "dicom", "volume.nrrd", "volume.nii.gz", "volume.mha" })
    {
      if (fs::exists(entry.path() / volume))
      {
        scan.Volume = (entry.path() / volume).string();
        break;
      }
    }
    if (truthFiles.size() > 1)
    {
      itkGenericExceptionMacro(<< scan.Folder << ": holds both " << truthFiles[0] << " and " << truthFiles[1]
                               << ": keep one truth file per scan");
    }
    if (truthFiles.empty() && !scan.Volume.empty())
    {
      itkGenericExceptionMacro(<< scan.Folder << ": has " << fs::path(scan.Volume).filename().string()
                               << " but no truth.json, annotations.csv or annotations.json (a scan without polyps "
                                  "needs an annotations file listing none)");
    }
    if (truthFiles.empty())
    {
      continue;
    }
    if (scan.Volume.empty())
    {
      itkGenericExceptionMacro(<< scan.Folder << ": has " << truthFiles[0]
                               << " but no dicom/ folder or volume.nrrd, volume.nii.gz, volume.mha");
    }
    scans.push_back(scan);
  }
  if (error)
  {
    itkGenericExceptionMacro(<< folder << ": cannot list (" << error.message() << ")");
  }
  std::sort(
    scans.begin(), scans.end(), [](const StudyCohortScan & a, const StudyCohortScan & b) { return a.Name < b.Name; });
  if (scans.empty())
  {
    itkGenericExceptionMacro(<< folder << ": no scan folders with a truth.json, annotations.csv or annotations.json");
  }
  return scans;
}

ScanTruth
LoadScanTruth(const StudyCohortScan & scan, const Image<float, 3> * image, std::ostream * log)
{
  if (scan.Source == ScanTruthSource::TruthJson)
  {
    ScanTruth truth = ReadScanTruth(scan.TruthFile);
    if (image != nullptr)
    {
      CheckTruthMatchesScan(truth, image, scan.TruthFile);
    }
    return truth;
  }
  return ReadAnnotations(scan.TruthFile, image, log);
}

JsonValue
StudyScanProvenance(const StudyCohortScan & scan)
{
  JsonValue entry = JsonValue::MakeObject();
  entry.Set("name", JsonValue::MakeString(scan.Name));
  if (scan.Source != ScanTruthSource::TruthJson)
  {
    entry.Set("annotations", JsonValue::MakeString(fs::path(scan.TruthFile).filename().string()));
    return entry;
  }
  const JsonValue truth = ReadJsonFile(scan.TruthFile);
  for (const char * key : { "generator", "seed" })
  {
    if (truth.Has(key))
    {
      entry.Set(key, truth.Get(key, scan.Folder));
    }
  }
  if (truth.Has("conditions") && truth.Get("conditions", scan.Folder).IsObject())
  {
    // A randomized phantom's stratum and the version of the family that drew it.
    const auto & conditions = truth.Get("conditions", scan.Folder);
    for (const char * key : { "stratum", "generator_version" })
    {
      if (conditions.Has(key))
      {
        entry.Set(key, conditions.Get(key, scan.Folder));
      }
    }
  }
  return entry;
}

} // end namespace Study
} // end namespace LinesOfCurvature
} // end namespace itk

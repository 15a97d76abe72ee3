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
#include "itkStreamlineWriters.h"
#include "itkAtomicFileWriter.h"
#include "itkMacro.h"

#include <cstdio>
#include <fstream>
#include <functional>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

namespace {
/** One DataArray element with the values produced by `each`, eight per line. */
template <typename TEach>
void
DataArray(std::ostream & out, const char * type, const char * name, unsigned int components, std::size_t n, TEach each)
{
  out << "        <DataArray type=\"" << type << "\"";
  if (name != nullptr)
  {
    out << " Name=\"" << name << "\"";
  }
  if (components > 1)
  {
    out << " NumberOfComponents=\"" << components << "\"";
  }
  out << " format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
  {
    out << (i % 8 == 0 ? "          " : " ");
    each(out, i);
    if (i % 8 == 7 || i + 1 == n)
    {
      out << "\n";
    }
  }
  out << "        </DataArray>\n";
}

std::string
Number(double v)
{
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

void
WriteAtomically(const std::string & fileName, const std::function<void(std::ostream &)> & write)
{
  AtomicFileWriter writer(fileName);
  {
    std::ofstream out(writer.GetTemporaryPath(), std::ios::binary);
    if (!out)
    {
      throw ExceptionObject(__FILE__, __LINE__, "cannot write " + fileName, "WriteStreamlines");
    }
    write(out);
    out.flush();
    if (!out)
    {
      throw ExceptionObject(__FILE__, __LINE__, "error while writing " + fileName, "WriteStreamlines");
    }
  }
  writer.Commit();
}
} // namespace

void
WriteStreamlinesVTP(std::ostream &                           out,
                    const std::vector<Streamline> &          streamlines,
                    const std::vector<StreamlineCellArray> & extra)
{
  for (const auto & e : extra)
  {
    if (e.Values.size() != streamlines.size())
    {
      itkGenericExceptionMacro(<< "WriteStreamlinesVTP: cell array '" << e.Name << "' has " << e.Values.size()
                               << " values for " << streamlines.size() << " streamlines");
    }
  }
  // Flat views of the points and of each line's connectivity.
  std::vector<const StreamlinePoint *> points;
  std::vector<std::size_t>             connectivity;
  std::vector<std::size_t>             offsets;
  std::vector<std::size_t>             lineIndex;
  for (std::size_t s = 0; s < streamlines.size(); ++s)
  {
    const auto & line = streamlines[s];
    if (line.Points.empty())
    {
      continue;
    }
    const std::size_t first = points.size();
    for (std::size_t i = 0; i < line.Points.size(); ++i)
    {
      points.push_back(&line.Points[i]);
      connectivity.push_back(first + i);
    }
    if (line.Loop)
    {
      connectivity.push_back(first);
    }
    offsets.push_back(connectivity.size());
    lineIndex.push_back(s);
  }
  const std::size_t nLines = offsets.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << points.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << nLines
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out << "      <PointData Normals=\"Normals\" Scalars=\"k1\">\n";
  DataArray(out, "Float64", "Normals", 3, points.size(), [&](std::ostream & o, std::size_t i) {
    o << Number(points[i]->Normal[0]) << " " << Number(points[i]->Normal[1]) << " " << Number(points[i]->Normal[2]);
  });
  DataArray(
    out, "Float64", "k1", 1, points.size(), [&](std::ostream & o, std::size_t i) { o << Number(points[i]->K1); });
  DataArray(
    out, "Float64", "k2", 1, points.size(), [&](std::ostream & o, std::size_t i) { o << Number(points[i]->K2); });
  out << "      </PointData>\n";
  out << "      <CellData Scalars=\"family\">\n";
  auto cell = [&](std::size_t i) -> const Streamline & { return streamlines[lineIndex[i]]; };
  DataArray(out, "Int32", "line", 1, nLines, [&](std::ostream & o, std::size_t i) { o << lineIndex[i]; });
  DataArray(
    out, "Int32", "family", 1, nLines, [&](std::ostream & o, std::size_t i) { o << static_cast<int>(cell(i).Family); });
  DataArray(out, "UInt8", "closed", 1, nLines, [&](std::ostream & o, std::size_t i) { o << (cell(i).Closed ? 1 : 0); });
  DataArray(out, "Float64", "length", 1, nLines, [&](std::ostream & o, std::size_t i) { o << Number(cell(i).Length); });
  DataArray(out, "Float64", "closure_gap", 1, nLines, [&](std::ostream & o, std::size_t i) {
    o << Number(cell(i).ClosureGap);
  });
  DataArray(out, "Int32", "backward_stop", 1, nLines, [&](std::ostream & o, std::size_t i) {
    o << static_cast<int>(cell(i).BackwardStop);
  });
  DataArray(out, "Int32", "forward_stop", 1, nLines, [&](std::ostream & o, std::size_t i) {
    o << static_cast<int>(cell(i).ForwardStop);
  });
  for (const auto & e : extra)
  {
    DataArray(out, "Float64", e.Name.c_str(), 1, nLines, [&](std::ostream & o, std::size_t i) {
      o << Number(e.Values[lineIndex[i]]);
    });
  }
  out << "      </CellData>\n";
  out << "      <Points>\n";
  DataArray(out, "Float64", "Points", 3, points.size(), [&](std::ostream & o, std::size_t i) {
    o << Number(points[i]->Position[0]) << " " << Number(points[i]->Position[1]) << " "
      << Number(points[i]->Position[2]);
  });
  out << "      </Points>\n";
  out << "      <Lines>\n";
  DataArray(out, "Int64", "connectivity", 1, connectivity.size(), [&](std::ostream & o, std::size_t i) {
    o << connectivity[i];
  });
  DataArray(out, "Int64", "offsets", 1, offsets.size(), [&](std::ostream & o, std::size_t i) { o << offsets[i]; });
  out << "      </Lines>\n";
  out << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
}

void
WriteStreamlinesVTK(std::ostream & out, const std::vector<Streamline> & streamlines)
{
  std::vector<const Streamline *> lines;
  std::size_t                     nPoints = 0, size = 0;
  for (const auto & line : streamlines)
  {
    if (line.Points.empty())
    {
      continue;
    }
    lines.push_back(&line);
    nPoints += line.Points.size();
    size += 1 + line.Points.size() + (line.Loop ? 1 : 0);
  }
  out << "# vtk DataFile Version 4.2\n"
      << "LinesOfCurvature streamlines (physical LPS mm)\n"
      << "ASCII\n"
      << "DATASET POLYDATA\n"
      << "POINTS " << nPoints << " double\n";
  for (const auto * line : lines)
  {
    for (const auto & p : line->Points)
    {
      out << Number(p.Position[0]) << " " << Number(p.Position[1]) << " " << Number(p.Position[2]) << "\n";
    }
  }
  out << "LINES " << lines.size() << " " << size << "\n";
  std::size_t first = 0;
  for (const auto * line : lines)
  {
    const std::size_t n = line->Points.size();
    out << n + (line->Loop ? 1 : 0);
    for (std::size_t i = 0; i < n; ++i)
    {
      out << " " << first + i;
    }
    if (line->Loop)
    {
      out << " " << first;
    }
    out << "\n";
    first += n;
  }
  out << "POINT_DATA " << nPoints << "\n"
      << "NORMALS Normals double\n";
  for (const auto * line : lines)
  {
    for (const auto & p : line->Points)
    {
      out << Number(p.Normal[0]) << " " << Number(p.Normal[1]) << " " << Number(p.Normal[2]) << "\n";
    }
  }
  // Every other array as FIELD data, which legacy readers always load (several SCALARS would need a flag).
  out << "FIELD PointArrays 2\n";
  for (const int which : { 1, 2 })
  {
    out << "k" << which << " 1 " << nPoints << " double\n";
    for (const auto * line : lines)
    {
      for (const auto & p : line->Points)
      {
        out << Number(which == 1 ? p.K1 : p.K2) << "\n";
      }
    }
  }
  out << "CELL_DATA " << lines.size() << "\n"
      << "FIELD CellArrays 7\n";
  auto cellArray = [&](const char * name, const char * type, auto value) {
    out << name << " 1 " << lines.size() << " " << type << "\n";
    for (const auto * line : lines)
    {
      out << value(*line) << "\n";
    }
  };
  cellArray("line", "int", [&](const Streamline & l) { return static_cast<long>(&l - streamlines.data()); });
  cellArray("family", "int", [](const Streamline & l) { return static_cast<int>(l.Family); });
  cellArray("closed", "int", [](const Streamline & l) { return l.Closed ? 1 : 0; });
  cellArray("length", "double", [](const Streamline & l) { return Number(l.Length); });
  cellArray("closure_gap", "double", [](const Streamline & l) { return Number(l.ClosureGap); });
  cellArray("backward_stop", "int", [](const Streamline & l) { return static_cast<int>(l.BackwardStop); });
  cellArray("forward_stop", "int", [](const Streamline & l) { return static_cast<int>(l.ForwardStop); });
}

void
WriteStreamlinesCSV(std::ostream & out, const std::vector<Streamline> & streamlines)
{
  out << "line,family,closed,x,y,z,nx,ny,nz,k1,k2\n";
  char row[512];
  for (std::size_t s = 0; s < streamlines.size(); ++s)
  {
    const auto & line = streamlines[s];
    for (const auto & p : line.Points)
    {
      std::snprintf(row,
                    sizeof(row),
                    "%zu,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.8g,%.8g\n",
                    s,
                    StreamlineFamilyName(line.Family),
                    line.Closed ? 1 : 0,
                    p.Position[0],
                    p.Position[1],
                    p.Position[2],
                    p.Normal[0],
                    p.Normal[1],
                    p.Normal[2],
                    p.K1,
                    p.K2);
      out << row;
    }
  }
}

void
WriteStreamlinesVTPFile(const std::string &                      fileName,
                        const std::vector<Streamline> &          streamlines,
                        const std::vector<StreamlineCellArray> & extra)
{
  WriteAtomically(fileName, [&](std::ostream & out) { WriteStreamlinesVTP(out, streamlines, extra); });
}

void
WriteStreamlinesVTKFile(const std::string & fileName, const std::vector<Streamline> & streamlines)
{
  WriteAtomically(fileName, [&](std::ostream & out) { WriteStreamlinesVTK(out, streamlines); });
}

void
WriteStreamlinesCSVFile(const std::string & fileName, const std::vector<Streamline> & streamlines)
{
  WriteAtomically(fileName, [&](std::ostream & out) { WriteStreamlinesCSV(out, streamlines); });
}

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

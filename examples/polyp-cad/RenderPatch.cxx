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
#include "RenderPatch.h"
#include "CommandLine.h"
#include "itkGaussianDerivativeField.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkAtomicFileWriter.h"
#include "itkVolumeGeometryFromImage.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkClipPolyData.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphere.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace polypcad {

namespace {
using namespace itk::LinesOfCurvature;

std::string
HU(double value)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%g HU", value);
  return text;
}

vtkSmartPointer<vtkPolyData>
PatchSurface(const CTImageType * image, const PatchView & view)
{
  // The voxels of the patch sphere (plus two voxels) into a VTK image in index units.
  using IndexType = CTImageType::IndexType;
  const auto                      region = image->GetBufferedRegion();
  CTImageType::PointType          centre;
  itk::ContinuousIndex<double, 3> ci;
  for (unsigned int a = 0; a < 3; ++a)
  {
    centre[a] = view.Center[a];
  }
  image->TransformPhysicalPointToContinuousIndex(centre, ci);
  IndexType lower, upper;
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double reach = view.Radius / image->GetSpacing()[a] + 2.0;
    const long   first = region.GetIndex(a);
    const long   last = first + static_cast<long>(region.GetSize(a)) - 1;
    lower[a] = std::max(first, static_cast<long>(std::floor(ci[a] - reach)));
    upper[a] = std::min(last, static_cast<long>(std::ceil(ci[a] + reach)));
    if (upper[a] - lower[a] < 1)
    {
      throw std::runtime_error("the patch centre lies outside the volume");
    }
  }
  vtkNew<vtkImageData> voxels;
  const int            nx = static_cast<int>(upper[0] - lower[0] + 1), ny = static_cast<int>(upper[1] - lower[1] + 1),
            nz = static_cast<int>(upper[2] - lower[2] + 1);
  voxels->SetDimensions(nx, ny, nz);
  voxels->SetOrigin(static_cast<double>(lower[0]), static_cast<double>(lower[1]), static_cast<double>(lower[2]));
  voxels->SetSpacing(1.0, 1.0, 1.0);
  voxels->AllocateScalars(VTK_FLOAT, 1);
  auto * out = static_cast<float *>(voxels->GetScalarPointer());
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const IndexType index = { { lower[0] + i, lower[1] + j, lower[2] + k } };
        *out++ = image->GetPixel(index);
      }
    }
  }
  vtkNew<vtkFlyingEdges3D> edges;
  edges->SetInputData(voxels);
  edges->SetValue(0, view.IsoValue);
  edges->ComputeNormalsOn();
  edges->ComputeGradientsOff();
  edges->ComputeScalarsOff();
  // Index -> physical LPS mm: origin + direction * diag(spacing) * index.
  vtkNew<vtkMatrix4x4> matrix;
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      matrix->SetElement(r, c, image->GetDirection()(r, c) * image->GetSpacing()[c]);
    }
    matrix->SetElement(r, 3, image->GetOrigin()[r]);
  }
  vtkNew<vtkTransform> transform;
  transform->SetMatrix(matrix);
  vtkNew<vtkTransformPolyDataFilter> toPhysical;
  toPhysical->SetInputConnection(edges->GetOutputPort());
  toPhysical->SetTransform(transform);
  vtkNew<vtkSphere> sphere;
  sphere->SetCenter(view.Center[0], view.Center[1], view.Center[2]);
  sphere->SetRadius(view.Radius);
  vtkNew<vtkClipPolyData> clip;
  clip->SetInputConnection(toPhysical->GetOutputPort());
  clip->SetClipFunction(sphere);
  clip->InsideOutOn(); // keep the inside of the sphere
  clip->Update();
  vtkSmartPointer<vtkPolyData> surface = clip->GetOutput();
  if (surface->GetNumberOfCells() == 0)
  {
    throw std::runtime_error("no iso-surface at " + HU(view.IsoValue) + " within the patch");
  }
  return surface;
}

/** The streamlines of one group as polylines, lifted 0.1 mm along their normals so the tubes sit on the wall. */
vtkSmartPointer<vtkPolyData>
Polylines(const PatchView & view, int family, bool selected)
{
  auto                 data = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints>    points;
  vtkNew<vtkCellArray> lines;
  for (std::size_t s = 0; s < view.Streamlines.size(); ++s)
  {
    const auto & line = view.Streamlines[s];
    const bool   isSelected = std::find(view.Selected.begin(), view.Selected.end(), s) != view.Selected.end();
    if (isSelected != selected || (!selected && static_cast<int>(line.Family) != family))
    {
      continue;
    }
    std::vector<vtkIdType> ids;
    std::array<double, 3>  last{ { 1e300, 1e300, 1e300 } };
    auto                   add = [&](const StreamlinePoint & p) {
      std::array<double, 3> q{};
      double                gap = 0.0;
      for (unsigned int a = 0; a < 3; ++a)
      {
        q[a] = p.Position[a] + 0.1 * p.Normal[a];
        gap += (q[a] - last[a]) * (q[a] - last[a]);
      }
      if (gap > 1e-8)
      {
        ids.push_back(points->InsertNextPoint(q.data()));
        last = q;
      }
    };
    for (const auto & p : line.Points)
    {
      add(p);
    }
    if (line.Loop && !line.Points.empty())
    {
      add(line.Points.front());
    }
    if (ids.size() >= 2)
    {
      lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
  }
  data->SetPoints(points);
  data->SetLines(lines);
  return data;
}

void
AddTubes(vtkRenderer * renderer, vtkPolyData * lines, double radius, const std::array<double, 3> & colour)
{
  if (lines->GetNumberOfCells() == 0)
  {
    return;
  }
  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputData(lines);
  tubes->SetRadius(radius);
  tubes->SetNumberOfSides(10);
  tubes->CappingOn();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(tubes->GetOutputPort());
  mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
  actor->GetProperty()->SetInterpolationToPhong();
  actor->GetProperty()->SetAmbient(0.25);
  actor->GetProperty()->SetDiffuse(0.75);
  actor->GetProperty()->SetSpecular(0.2);
  actor->GetProperty()->SetSpecularPower(30.0);
  renderer->AddActor(actor);
}

/** Flat 2-D rectangles (display pixels) with their own colours. */
void
AddRectangles(vtkRenderer *                              renderer,
              const std::vector<std::array<double, 4>> & boxes,
              const std::vector<std::array<double, 3>> & colours)
{
  vtkNew<vtkPoints>            points;
  vtkNew<vtkCellArray>         quads;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  for (std::size_t b = 0; b < boxes.size(); ++b)
  {
    const auto &    r = boxes[b];
    const vtkIdType ids[4] = { points->InsertNextPoint(r[0], r[1], 0.0),
                               points->InsertNextPoint(r[2], r[1], 0.0),
                               points->InsertNextPoint(r[2], r[3], 0.0),
                               points->InsertNextPoint(r[0], r[3], 0.0) };
    quads->InsertNextCell(4, ids);
    rgb->InsertNextTuple3(
      std::round(255.0 * colours[b][0]), std::round(255.0 * colours[b][1]), std::round(255.0 * colours[b][2]));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(quads);
  data->GetCellData()->SetScalars(rgb);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(data);
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarModeToUseCellData();
  vtkNew<vtkActor2D> actor;
  actor->SetMapper(mapper);
  renderer->AddActor2D(actor);
}

void
AddText(vtkRenderer * renderer, const std::string & text, double x, double y, int size, bool right = false)
{
  vtkNew<vtkTextActor> actor;
  actor->SetInput(text.c_str());
  actor->SetDisplayPosition(static_cast<int>(x), static_cast<int>(y));
  actor->GetTextProperty()->SetFontSize(size);
  actor->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
  actor->GetTextProperty()->SetJustification(right ? VTK_TEXT_RIGHT : VTK_TEXT_LEFT);
  renderer->AddActor2D(actor);
}

std::array<double, 3>
Unit(std::array<double, 3> v)
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(n > 0.0))
  {
    throw std::runtime_error("the wall normal at the patch centre is undefined");
  }
  return { { v[0] / n, v[1] / n, v[2] / n } };
}
} // namespace

std::array<int, 2>
ParseRenderSize(const std::string & text, const std::string & option)
{
  int  w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
  {
    throw UsageError("--" + option + ": expected WxH with 16..8192 pixels each, got '" + text + "'");
  }
  return { { w, h } };
}

std::array<double, 3>
PatchViewNormal(const CTImageType * image, const std::array<double, 3> & center, double sigma, double isoValue)
{
  const VolumeGeometry    geometry = MakeVolumeGeometry(image);
  GaussianDerivativeField field(image->GetBufferPointer(), geometry, sigma);
  IsoSurfaceEvaluator     evaluator(field);
  const double            d = geometry.VoxelDiagonal();
  const auto              projected = evaluator.Project(center, isoValue, d / 20.0, 4.0 * d);
  const auto              g = evaluator.Evaluate(projected.Success ? projected.Point : center);
  if (!projected.Success || g.Status == GeometryStatus::Outside || g.Status == GeometryStatus::Flat)
  {
    throw std::runtime_error("no iso-surface at " + HU(isoValue) + " near the patch centre");
  }
  return Unit({ { g.Normal[0], g.Normal[1], g.Normal[2] } });
}

void
WritePatchSurfaceVTP(const CTImageType * image, const PatchView & view, const std::string & fileName)
{
  const auto                   surface = PatchSurface(image, view);
  AtomicFileWriter             file(fileName);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(surface);
  writer->SetFileName(file.GetTemporaryPath().c_str());
  writer->SetDataModeToBinary();
  if (writer->Write() != 1)
  {
    throw std::runtime_error(fileName + ": cannot write the surface");
  }
  file.Commit();
}

void
WriteRenderWindowPNG(vtkRenderWindow * window, const std::string & fileName)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  AtomicFileWriter     file(fileName);
  vtkNew<vtkPNGWriter> png;
  png->SetInputConnection(grab->GetOutputPort());
  png->SetFileName(file.GetTemporaryPath().c_str());
  png->Write();
  if (png->GetErrorCode() != 0)
  {
    throw std::runtime_error(fileName + ": cannot write the PNG");
  }
  file.Commit();
}

void
RenderPatchPNG(const CTImageType * image, const PatchView & view, int width, int height, const std::string & fileName)
{
  const auto surface = PatchSurface(image, view);
  EnsureRenderingDisplay();

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(BackgroundColour[0], BackgroundColour[1], BackgroundColour[2]);
  renderer->TwoSidedLightingOn();

  vtkNew<vtkPolyDataMapper> wallMapper;
  wallMapper->SetInputData(surface);
  wallMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> wall;
  wall->SetMapper(wallMapper);
  wall->GetProperty()->SetColor(WallColour[0], WallColour[1], WallColour[2]);
  wall->GetProperty()->SetInterpolationToPhong();
  wall->GetProperty()->SetAmbient(0.12);
  wall->GetProperty()->SetDiffuse(0.8);
  wall->GetProperty()->SetSpecular(0.25);
  wall->GetProperty()->SetSpecularPower(20.0);
  renderer->AddActor(wall);

  const double tube = std::max(0.12, view.Radius / 100.0); // 0.16 mm on a 16 mm patch
  if (view.ShowMaximum)
  {
    AddTubes(renderer, Polylines(view, static_cast<int>(StreamlineFamily::Maximum), false), tube, MaximumLineColour);
  }
  if (view.ShowMinimum)
  {
    AddTubes(renderer, Polylines(view, static_cast<int>(StreamlineFamily::Minimum), false), tube, MinimumLineColour);
  }
  AddTubes(renderer, Polylines(view, 0, true), 2.0 * tube, SelectedLineColour);

  // Camera on the lumen side, on the normal through the centre, the patch filling the view.
  const double viewAngle = 40.0;
  const double distance = 1.25 * view.Radius / std::tan(0.5 * viewAngle * M_PI / 180.0);
  const auto   n = Unit(view.Normal);
  // Up: the superior direction (+z in LPS) in the image plane, or posterior (+y) when looking along z.
  std::array<double, 3> up{ { 0.0, 0.0, 1.0 } };
  if (std::abs(n[2]) > 0.9)
  {
    up = { { 0.0, -1.0, 0.0 } };
  }
  const double along = up[0] * n[0] + up[1] * n[1] + up[2] * n[2];
  up = Unit({ { up[0] - along * n[0], up[1] - along * n[1], up[2] - along * n[2] } });
  vtkCamera * camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(view.Center[0], view.Center[1], view.Center[2]);
  camera->SetPosition(
    view.Center[0] + distance * n[0], view.Center[1] + distance * n[1], view.Center[2] + distance * n[2]);
  camera->SetViewUp(up[0], up[1], up[2]);
  camera->SetViewAngle(viewAngle);
  camera->SetClippingRange(std::max(0.5, distance - 2.0 * view.Radius), distance + 2.0 * view.Radius);

  // Caption (top left) over the family swatches, scale bar at the focal plane (bottom left).
  std::vector<std::array<double, 4>> boxes;
  std::vector<std::array<double, 3>> colours;
  std::vector<std::string>           labels;
  if (view.ShowMaximum)
  {
    labels.push_back("lines of maximum curvature (e1)");
    colours.push_back(MaximumLineColour);
  }
  if (view.ShowMinimum)
  {
    labels.push_back("lines of minimum curvature (e2)");
    colours.push_back(MinimumLineColour);
  }
  if (view.ShowSelectedLegend)
  {
    labels.push_back("selected neck lines (paper 5.1)");
    colours.push_back(SelectedLineColour);
  }
  const int         font = std::max(10, height / 40);
  const std::size_t first = view.Caption.empty() ? 1 : 2; // the caption takes the first line
  {
    // Dark panels under the legend and the scale bar keep the text readable over the wall.
    std::size_t characters = view.Caption.size();
    for (const auto & label : labels)
    {
      characters = std::max(characters, label.size() + 4);
    }
    const double lines = static_cast<double>(labels.size() + first - 1);
    const double panelWidth = std::min(static_cast<double>(width) - 4.0, 16.0 + 0.58 * font * characters);
    AddRectangles(renderer,
                  { { { 4.0, height - 1.6 * font * lines - 0.5 * font, panelWidth, height - 2.0 } },
                    { { 4.0, 2.0, std::min(width - 4.0, 24.0 + 15.0 * font), 26.0 + 1.2 * font } } },
                  { BackgroundColour, BackgroundColour });
  }
  for (std::size_t i = 0; i < labels.size(); ++i)
  {
    const double y = height - 1.6 * font * (i + first);
    boxes.push_back({ { 10.0, y, 10.0 + 1.8 * font, y + 0.7 * font } });
    AddText(renderer, labels[i], 16.0 + 2.0 * font, y - 0.15 * font, font);
  }
  const double pixelsPerMM = height / (2.0 * distance * std::tan(0.5 * viewAngle * M_PI / 180.0));
  double       bar = 10.0;
  for (const double candidate : { 10.0, 5.0, 2.0, 1.0 })
  {
    bar = candidate;
    if (candidate * pixelsPerMM <= 0.3 * width)
    {
      break;
    }
  }
  const double barPixels = bar * pixelsPerMM;
  boxes.push_back({ { 10.0, 10.0, 10.0 + barPixels, 14.0 } });
  boxes.push_back({ { 10.0, 6.0, 12.0, 18.0 } });
  boxes.push_back({ { 8.0 + barPixels, 6.0, 10.0 + barPixels, 18.0 } });
  for (int i = 0; i < 3; ++i)
  {
    colours.push_back({ { 0.95, 0.95, 0.95 } });
  }
  char scale[64];
  std::snprintf(scale, sizeof(scale), "%g mm (at the patch centre)", bar);
  AddText(renderer, scale, 10.0, 22.0, font);
  AddRectangles(renderer, boxes, colours);
  if (!view.Caption.empty())
  {
    AddText(renderer, view.Caption, 10.0, height - 1.6 * font, font);
  }

  vtkRenderWindow * window = SharedOffscreenWindow(width, height);
  window->AddRenderer(renderer);
  window->Render();
  WriteRenderWindowPNG(window, fileName);
  window->RemoveRenderer(renderer);
}

} // namespace polypcad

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
#ifndef itkStreamlineSet_h
#define itkStreamlineSet_h

#include "itkDataObject.h"
#include "itkMesh.h"
#include "itkObjectFactory.h"
#include "itkLineCell.h"
#include "itkVector.h"
#include "itkEnumNameTable.h"

#include <array>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Tracing {

/** Which principal-direction field a streamline follows: e1 (k1, "maximum") or e2 (k2, "minimum"). */
enum class StreamlineFamily : std::uint8_t
{
  Maximum = 0,
  Minimum = 1
};

/** "max" or "min": the words the command line, the CSV and the .vtp files use. */
inline const char *
StreamlineFamilyName(StreamlineFamily family)
{
  return family == StreamlineFamily::Maximum ? "max" : "min";
}

/** Why one end of a streamline ended (paper §4.2.2 tracing, §4.2.3 spacing). */
enum class StreamlineStopReason : std::uint8_t
{
  None = 0,             ///< not traced (the other half of a closed streamline)
  LeftPatch = 1,        ///< the next point would lie farther than the patch radius from the patch centre
  LeftImage = 2,        ///< the next point (or a Runge-Kutta stage) would lie outside the voxel grid
  TooClose = 3,         ///< the next point would come closer than d_v to another streamline of the family
  Closed = 4,           ///< the streamline returned near one of its own earlier points after enough arc length
  MaximumSteps = 5,     ///< the bound on integration steps per half was reached
  Flat = 6,             ///< |grad f| vanished: no surface, no direction
  Umbilic = 7,          ///< k1 ~ k2: the principal directions are undefined
  ProjectionFailed = 8, ///< the next point could not be projected back onto the iso-surface
  Stalled = 9,          ///< the step made no progress along the line (direction reversed or vanished)
  Retraced = 10         ///< the line came back onto its own earlier points (a closed orbit traced once round)
};

inline const char *
StreamlineStopReasonName(StreamlineStopReason reason)
{
  using R = StreamlineStopReason;
  static constexpr NamedEnumerator<R> names[] = {
    { R::None, "none" },          { R::LeftPatch, "left-patch" }, { R::LeftImage, "left-image" },
    { R::TooClose, "too-close" }, { R::Closed, "closed" },        { R::MaximumSteps, "maximum-steps" },
    { R::Flat, "flat" },          { R::Umbilic, "umbilic" },      { R::ProjectionFailed, "projection-failed" },
    { R::Stalled, "stalled" },    { R::Retraced, "retraced" }
  };
  return NameInTable(names, reason);
}

constexpr unsigned int NumberOfStreamlineStopReasons = 11;

/** One point of a streamline: on the iso-surface, in physical (LPS) mm. */
struct StreamlinePoint
{
  std::array<double, 3> Position{ { 0.0, 0.0, 0.0 } };
  /** Unit normal N = -grad f / |grad f| (into the air). */
  std::array<double, 3> Normal{ { 0.0, 0.0, 0.0 } };
  double                K1{ 0.0 }; ///< 1/mm
  double                K2{ 0.0 }; ///< 1/mm
};

/** One line of curvature.  Points are in tracing order along the line: the backward half reversed, the
 * seed, the forward half.  A closed line comes back near itself (§5.2); it is a loop, whose last point joins its
 * first, only when its ends lie within the closure distance. */
struct Streamline
{
  StreamlineFamily             Family{ StreamlineFamily::Maximum };
  std::array<double, 3>        Seed{ { 0.0, 0.0, 0.0 } }; ///< the seed, on the iso-surface (mm)
  std::size_t                  SeedIndex{ 0 };            ///< index of the seed in Points
  std::vector<StreamlinePoint> Points;
  double                       Length{ 0.0 }; ///< arc length of the polyline (mm), a loop's closing segment included
  bool                         Closed{ false };
  /** Closed, and its ends lie within the closure distance: the segment from the last point to the first belongs
   * to the line (drawn, and summed into its length and winding angle). */
  bool Loop{ false };
  /** For a closed streamline: how far apart (mm) the line comes where it closes (the miss distance at its seed,
   * or the closest approach of two of its points with the closure arc length between them); -1 otherwise. */
  double ClosureGap{ -1.0 };
  /** Why the backward half (at Points.front()) and the forward half (at Points.back()) ended. */
  StreamlineStopReason BackwardStop{ StreamlineStopReason::None };
  StreamlineStopReason ForwardStop{ StreamlineStopReason::None };
};

/** How the seeding of one family ended, and what happened to its seeds. */
struct StreamlineFamilySummary
{
  bool Traced{ false }; ///< this family was requested
  /** Empty when at least one streamline was traced; otherwise why none was (e.g. no surface at the seed). */
  std::string  EmptyReason;
  unsigned int SeedsTried{ 0 };      ///< seeds taken from the queue (or given)
  unsigned int SeedsRejected{ 0 };   ///< closer than d_v to a streamline, outside the patch, or not projectable
  unsigned int SeedsDegenerate{ 0 }; ///< seeds at a flat or umbilic point: no line started there
  bool         ReachedMaximumStreamlines{ false };
  /** Number of streamline ends (and degenerate seeds) per StreamlineStopReason. */
  std::array<unsigned int, NumberOfStreamlineStopReasons> StopCounts{};
};

/** The streamline polylines as an itk::Mesh: each streamline a chain of LineCells between consecutive
 * points (a closed one also joins its last point to its first); point data (nx, ny, nz, k1, k2); cell
 * data the streamline's index in the set. */
using StreamlineMeshPointData = Vector<double, 5>;
using StreamlineMeshTraits = DefaultStaticMeshTraits<StreamlineMeshPointData, 3, 1, double, double, unsigned int>;
using StreamlineMeshType = Mesh<StreamlineMeshPointData, 3, StreamlineMeshTraits>;

} // end namespace Tracing
} // end namespace LinesOfCurvature

/** \class StreamlineSet
 * \brief A set of lines of curvature on a surface (paper §4.2.2-4.2.3): the output of
 * CurvatureStreamlineSource, and the input of the feature calculation (§5).
 *
 * Per point: position, normal, k1, k2 (LinesOfCurvature::StreamlinePoint); per streamline: family,
 * seed, length, closed flag and closure gap, and why each end stopped (LinesOfCurvature::Streamline);
 * per family: how seeding ended (LinesOfCurvature::StreamlineFamilySummary).  ToMesh() gives the same
 * polylines as an itk::Mesh for ITK pipelines.
 *
 * \ingroup LinesOfCurvature */
class StreamlineSet : public DataObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(StreamlineSet);

  using Self = StreamlineSet;
  using Superclass = DataObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  using StreamlineType = LinesOfCurvature::Streamline;
  using FamilyType = LinesOfCurvature::StreamlineFamily;
  using SummaryType = LinesOfCurvature::StreamlineFamilySummary;
  using MeshType = LinesOfCurvature::StreamlineMeshType;

  itkNewMacro(Self);
  itkTypeMacro(StreamlineSet, DataObject);

  std::vector<StreamlineType> &
  GetStreamlines()
  {
    return m_Streamlines;
  }
  const std::vector<StreamlineType> &
  GetStreamlines() const
  {
    return m_Streamlines;
  }
  void
  SetStreamlines(std::vector<StreamlineType> streamlines)
  {
    m_Streamlines = std::move(streamlines);
    this->Modified();
  }

  SummaryType &
  GetSummary(FamilyType family)
  {
    return m_Summaries[static_cast<unsigned int>(family)];
  }
  const SummaryType &
  GetSummary(FamilyType family) const
  {
    return m_Summaries[static_cast<unsigned int>(family)];
  }

  /** Number of streamlines of a family. */
  std::size_t
  GetNumberOfStreamlines(FamilyType family) const
  {
    std::size_t n = 0;
    for (const auto & s : m_Streamlines)
    {
      n += s.Family == family ? 1 : 0;
    }
    return n;
  }
  /** Number of points of a family's streamlines. */
  std::size_t
  GetNumberOfPoints(FamilyType family) const
  {
    std::size_t n = 0;
    for (const auto & s : m_Streamlines)
    {
      n += s.Family == family ? s.Points.size() : 0;
    }
    return n;
  }
  /** Number of closed streamlines of a family. */
  std::size_t
  GetNumberOfClosedStreamlines(FamilyType family) const
  {
    std::size_t n = 0;
    for (const auto & s : m_Streamlines)
    {
      n += s.Family == family && s.Closed ? 1 : 0;
    }
    return n;
  }

  /** The polylines as an itk::Mesh (see StreamlineMeshType). */
  MeshType::Pointer
  ToMesh() const
  {
    auto                      mesh = MeshType::New();
    MeshType::PointIdentifier next = 0;
    MeshType::CellIdentifier  cellId = 0;
    for (std::size_t s = 0; s < m_Streamlines.size(); ++s)
    {
      const auto & line = m_Streamlines[s];
      if (line.Points.empty())
      {
        continue;
      }
      const MeshType::PointIdentifier first = next;
      for (const auto & p : line.Points)
      {
        MeshType::PointType point;
        MeshType::PixelType data;
        for (unsigned int a = 0; a < 3; ++a)
        {
          point[a] = p.Position[a];
          data[a] = p.Normal[a];
        }
        data[3] = p.K1;
        data[4] = p.K2;
        mesh->SetPoint(next, point);
        mesh->SetPointData(next, data);
        ++next;
      }
      // ITK 5.2 has no poly-line cell: each streamline is a chain of line cells that share points.
      using LineType = LineCell<MeshType::CellType>;
      const auto count = static_cast<MeshType::PointIdentifier>(line.Points.size());
      const auto segments = line.Loop && count > 2 ? count : count - 1;
      for (MeshType::PointIdentifier i = 0; i < segments; ++i)
      {
        MeshType::CellAutoPointer cell;
        cell.TakeOwnership(new LineType);
        cell->SetPointId(0, first + i);
        cell->SetPointId(1, first + (i + 1) % count);
        mesh->SetCell(cellId, cell);
        mesh->SetCellData(cellId, static_cast<unsigned int>(s));
        ++cellId;
      }
    }
    return mesh;
  }

  void
  Initialize() override
  {
    Superclass::Initialize();
    m_Streamlines.clear();
    m_Summaries = {};
  }

  /** Copies the streamlines and summaries of another StreamlineSet (pipeline grafting). */
  void
  Graft(const DataObject * data) override
  {
    const auto * other = dynamic_cast<const Self *>(data);
    if (other == nullptr)
    {
      itkExceptionMacro("cannot graft a " << (data ? data->GetNameOfClass() : "null object")
                                          << " onto a StreamlineSet");
    }
    m_Streamlines = other->m_Streamlines;
    m_Summaries = other->m_Summaries;
  }

protected:
  StreamlineSet() = default;
  ~StreamlineSet() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override
  {
    Superclass::PrintSelf(os, indent);
    os << indent << "Streamlines: " << m_Streamlines.size() << std::endl;
    for (const FamilyType family : { FamilyType::Maximum, FamilyType::Minimum })
    {
      const auto & summary = GetSummary(family);
      os << indent << LinesOfCurvature::StreamlineFamilyName(family) << ": " << GetNumberOfStreamlines(family)
         << " streamlines, " << GetNumberOfPoints(family) << " points, " << GetNumberOfClosedStreamlines(family)
         << " closed; traced " << summary.Traced << ", seeds tried " << summary.SeedsTried << ", rejected "
         << summary.SeedsRejected << ", degenerate " << summary.SeedsDegenerate << ", maximum streamlines reached "
         << summary.ReachedMaximumStreamlines;
      if (!summary.EmptyReason.empty())
      {
        os << ", empty: " << summary.EmptyReason;
      }
      os << "; stops:";
      for (unsigned int r = 0; r < LinesOfCurvature::NumberOfStreamlineStopReasons; ++r)
      {
        if (summary.StopCounts[r] > 0)
        {
          os << " "
             << LinesOfCurvature::StreamlineStopReasonName(static_cast<LinesOfCurvature::StreamlineStopReason>(r))
             << " " << summary.StopCounts[r];
        }
      }
      os << std::endl;
    }
  }

private:
  std::vector<StreamlineType> m_Streamlines;
  std::array<SummaryType, 2>  m_Summaries{};
};

} // end namespace itk

#endif

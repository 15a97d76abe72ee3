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
#ifndef PolypCadDetectSupport_h
#define PolypCadDetectSupport_h

// What `detect` and `study` share: the CAD options, one run on a volume, and the detect output folder.
#include "CommandLine.h"
#include "itkCTVolumeReader.h"
#include "itkAtomicOutputFolder.h"
#include "itkPolypCadApplication.h"
#include "itkPolypCadPipeline.h"

#include <array>
#include <string>

namespace polypcad {

struct DetectSettings
{
  itk::LinesOfCurvature::PolypCadParameters Parameters;
  /** The options as given; its tracer settings are applied over the defaults for each scan's voxel size. */
  itk::LinesOfCurvature::PolypCadRequest Request;
  std::string                            ModelSource;
  std::string                            OperatingPoint; ///< as applied: "fp=N" or "threshold=T"
  bool                                   Quiet{ false };
  bool                                   Verbose{ false };  ///< the lumen's decisions on standard error
  std::string                            Render{ "marks" }; ///< --render: none, marks or all
};

/** --threads, --scoring, --model, --threshold, --sigma, --iso, --interpolation, --integrator, --termination,
 * --closure-distance, --closure-arc, --max-steps, --hyperbolic-tolerance, --quiet. */
void
AddDetectOptions(CommandLine & cli);
DetectSettings
ReadDetectOptions(const CommandLine & cli);

/** The candidates of an earlier run's candidates.csv (id, centre, voxels, volume, extent, mean shape index and
 * curvedness), for detect --candidates-from. */
std::vector<itk::LinesOfCurvature::PolypCandidate>
ReadCandidateList(const std::string & file);

/** The CAD run on a volume read from `source` (named in messages), with a progress bar named `task`. */
itk::LinesOfCurvature::PolypCadResult
RunDetectOn(const itk::LinesOfCurvature::CTImageType * image,
            DetectSettings &                           settings,
            const std::string &                        task,
            const std::string &                        source);

/** ",x,y,z" of a candidate centre in mm with three decimals, as every candidates.csv gives it. */
std::string
CentreCsvFields(const std::array<double, 3> & centre);

/** candidates.csv, marks.json, streamlines.vtp and summary.json into the (uncommitted) folder; `readSeconds`, when
 * not negative, is the time the volume took to read (summary.json seconds.read). */
void
WriteDetectFolder(itk::LinesOfCurvature::AtomicOutputFolder &   folder,
                  const itk::LinesOfCurvature::PolypCadResult & result,
                  const itk::LinesOfCurvature::CTImageType *    image,
                  const DetectSettings &                        settings,
                  const std::string &                           source,
                  double                                        readSeconds = -1.0);

} // namespace polypcad

#endif

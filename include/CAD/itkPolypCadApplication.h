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
#ifndef itkPolypCadApplication_h
#define itkPolypCadApplication_h

#include "LinesOfCurvatureCADExport.h"
#include "itkCTVolumeReader.h"
#include "itkOptionNames.h"
#include "itkPolypCadPipeline.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Cad {

/** What the command line (polyp-cad detect and study) and the Python package (detect) share about a CAD run:
 * its settings by name (PolypCadRequest), how they become PolypCadParameters (MakePolypCadSettings,
 * ApplyTracerSettings) with the same checks and the same words, and the scan's identifying DICOM attributes
 * (ScanIdentityOf).  Each front end only spells the settings as its users do (--operating-point,
 * operating_point). */

inline const std::vector<NamedValue<ScoringMode>> &
ScoringNames()
{
  static const std::vector<NamedValue<ScoringMode>> names{ { "logistic", ScoringMode::Logistic },
                                                           { "paper", ScoringMode::Features },
                                                           { "features", ScoringMode::Features } };
  return names;
}
inline const std::vector<NamedValue<CleansingMode>> &
CleansingNames()
{
  static const std::vector<NamedValue<CleansingMode>> names{
    { CleansingModeName(CleansingMode::Off), CleansingMode::Off },
    { CleansingModeName(CleansingMode::Auto), CleansingMode::Auto },
    { CleansingModeName(CleansingMode::On), CleansingMode::On }
  };
  return names;
}

/** A setting of a CAD run that cannot be used: Setting() names it as the command line does, without dashes
 * ("operating-point"); what() says what is wrong, without the setting's name. */
class LinesOfCurvatureCAD_EXPORT PolypCadSettingError : public std::invalid_argument
{
public:
  PolypCadSettingError(std::string setting, const std::string & what)
      : std::invalid_argument(what)
      , m_Setting(std::move(setting))
  {}
  const std::string &
  Setting() const
  {
    return m_Setting;
  }

private:
  std::string m_Setting;
};

/** The settings of a CAD run as a user gives them, with the defaults of polyp-cad detect. */
struct PolypCadRequest
{
  std::string Scoring{ "logistic" }; ///< logistic | paper | features (the paper's two features)
  std::string ModelFile;             ///< a scoring model's JSON file; empty: ModelText, or the built-in model
  std::string ModelText;             ///< a scoring model as JSON text (used when ModelFile is empty)
  std::string OperatingPoint;        ///< "fp=N" or "threshold=T"; empty: Threshold, or the model's own point
  double      Threshold{ std::numeric_limits<double>::quiet_NaN() }; ///< the same as threshold=T; NaN: not given
  double      Sigma{ 2.0 };
  double      IsoValue{ -650.0 };
  std::string Interpolation{ "linear" };
  double      HyperbolicTolerance{ 0.01 };
  std::string Cleansing{ "auto" };
  unsigned    Threads{ 0 }; ///< 0: ITK's default
  // The tracer, over its defaults for the scan's voxel size (ApplyTracerSettings).
  std::string Integrator{ "euler" };
  std::string Termination{ "paper" };
  double      ClosureDistance{ 1.0 };
  double      ClosureArcLength{ 5.0 };
  unsigned    MaximumStepsPerHalf{ 2000 };
};

/** A request made into parameters. */
struct PolypCadSettings
{
  PolypCadParameters Parameters;
  std::string        ModelSource;    ///< "built-in", the model file, or "model" (given as text)
  std::string        OperatingPoint; ///< as applied: "fp=N" or "threshold=T"
  PolypCadRequest    Request;
};

/** Checks the request and makes its parameters: scoring, model (a model with a feature the module does not
 * compute is refused), operating point, derivative scale, iso-value, interpolation, hyperbolic tolerance,
 * cleansing, threads.  Throws PolypCadSettingError for a setting that cannot be used, and itk::ExceptionObject
 * or std::runtime_error for a model file that cannot be read. */
LinesOfCurvatureCAD_EXPORT PolypCadSettings
MakePolypCadSettings(const PolypCadRequest & request);

/** The tracer's parameters for a scan: its defaults for the scan's voxel size, then the request's integrator,
 * termination rule, closure distance and arc, and step bound. */
LinesOfCurvatureCAD_EXPORT void
ApplyTracerSettings(PolypCadParameters &             parameters,
                    const PolypCadRequest &          request,
                    const CTImageType::SpacingType & spacing);

/** An error's description as one plain line for a user: ITK's "ITK ERROR: " and "Class(0x...): " prefixes
 * removed, line breaks made spaces, trailing spaces dropped. */
LinesOfCurvatureCAD_EXPORT std::string
                           OneLineErrorMessage(std::string what);

/** A DICOM attribute of a volume's metadata ("0020|000e"), without its trailing padding; empty when absent. */
LinesOfCurvatureCAD_EXPORT std::string
                           DicomAttribute(const MetaDataDictionary & dictionary, const std::string & tag);

/** The attributes that name the scan a CAD result belongs to. */
struct ScanIdentity
{
  std::string PatientID;           ///< (0010,0020)
  std::string StudyInstanceUID;    ///< (0020,000D)
  std::string SeriesInstanceUID;   ///< (0020,000E)
  std::string FrameOfReferenceUID; ///< (0020,0052)
};
LinesOfCurvatureCAD_EXPORT ScanIdentity
ScanIdentityOf(const MetaDataDictionary & dictionary);

} // end namespace Cad
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

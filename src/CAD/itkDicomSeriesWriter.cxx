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
#include "itkDicomSeriesWriter.h"

#include "itkGDCMImageIO.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkImageSeriesWriter.h"
#include "itkAtomicOutputFolder.h"
#include "itkMetaDataObject.h"
#include "itksys/SystemTools.hxx"

#include "gdcmUIDGenerator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

namespace {
std::string
Format(const char * format, double a, double b, double c)
{
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

std::string
NewUID()
{
  gdcm::UIDGenerator generator;
  return generator.Generate();
}

using ShortImage = Image<short, 3>;

/** Refuses what a DICOM series cannot hold: no image, a partly buffered one, direction cosines that are not
 * orthonormal. */
void
CheckSeriesImage(const CTImageType * image, const std::string & folder)
{
  if (image == nullptr || image->GetBufferedRegion().GetNumberOfPixels() == 0)
  {
    itkGenericExceptionMacro(<< folder << ": no image to write");
  }
  if (image->GetBufferedRegion() != image->GetLargestPossibleRegion())
  {
    itkGenericExceptionMacro(<< folder << ": the image is not fully buffered");
  }
  const auto direction = image->GetDirection();
  for (unsigned int a = 0; a < 3; ++a)
  {
    for (unsigned int b = 0; b < 3; ++b)
    {
      double dot = 0.0;
      for (unsigned int r = 0; r < 3; ++r)
      {
        dot += direction(r, a) * direction(r, b);
      }
      if (std::abs(dot - (a == b ? 1.0 : 0.0)) > 1e-4)
      {
        itkGenericExceptionMacro(<< folder << ": the direction cosines are not orthonormal; DICOM cannot store them");
      }
    }
  }
}

/** HU as signed 16 bit (rounded, clamped to what the rescale intercept lets 16 bits hold; not-a-number as the lowest);
 * GDCMImageIO subtracts the intercept when it stores them. */
ShortImage::Pointer
StoredValues(const CTImageType * image, double rescaleIntercept)
{
  using ShortImage = Image<short, 3>;
  auto stored = ShortImage::New();
  stored->CopyInformation(image);
  stored->SetRegions(image->GetLargestPossibleRegion());
  stored->Allocate();
  {
    const double                          lo = -32768.0 + rescaleIntercept;
    const double                          hi = 32767.0 + rescaleIntercept;
    ImageRegionConstIterator<CTImageType> in(image, image->GetLargestPossibleRegion());
    ImageRegionIterator<ShortImage>       out(stored, stored->GetLargestPossibleRegion());
    for (; !in.IsAtEnd(); ++in, ++out)
    {
      const double v = std::isfinite(in.Get()) ? std::round(static_cast<double>(in.Get())) : lo;
      out.Set(static_cast<short>(std::min(std::max(v, std::max(lo, -32768.0)), std::min(hi, 32767.0))));
    }
  }
  return stored;
}

/** The series' date and time (DA, TM): options.SeriesDateTime (YYYYMMDDHHMMSS), or now (UTC). */
void
SeriesDateAndTime(const DicomSeriesOptions & options,
                  const std::string &        folder,
                  std::string &              date,
                  std::string &              time)
{
  if (options.SeriesDateTime.empty())
  {
    char              text[16];
    const std::time_t now = std::time(nullptr);
    std::tm           tm{};
    gmtime_r(&now, &tm);
    std::strftime(text, sizeof(text), "%Y%m%d%H%M%S", &tm);
    date.assign(text, 8);
    time.assign(text + 8);
  }
  else
  {
    const std::string & t = options.SeriesDateTime;
    if (t.size() != 14 || t.find_first_not_of("0123456789") != std::string::npos)
    {
      itkGenericExceptionMacro(<< folder << ": the series date and time \"" << t << "\" is not YYYYMMDDHHMMSS");
    }
    date = t.substr(0, 8);
    time = t.substr(8);
  }
}

/** What every slice of the series shares. */
struct SeriesIdentity
{
  std::string Study, Series, Frame, Date, Time, Orientation;
  bool        Axial{ true };
};

/** The attributes of slice k. */
void
FillSliceDictionary(MetaDataDictionary &       d,
                    const CTImageType *        image,
                    unsigned int               k,
                    const DicomSeriesOptions & options,
                    const SeriesIdentity &     id)
{
  const auto direction = image->GetDirection();
  const auto spacing = image->GetSpacing();
  auto set = [&d](const char * tag, const std::string & value) { EncapsulateMetaData<std::string>(d, tag, value); };
  CTImageType::IndexType index{ { 0, 0, static_cast<IndexValueType>(k) } };
  CTImageType::PointType position;
  image->TransformIndexToPhysicalPoint(index, position);
  double location = 0.0;
  for (unsigned int r = 0; r < 3; ++r)
  {
    location += position[r] * direction(r, 2);
  }
  set("0008|0008", id.Axial ? "ORIGINAL\\PRIMARY\\AXIAL" : "DERIVED\\SECONDARY\\REFORMATTED");
  set("0008|0016", "1.2.840.10008.5.1.4.1.1.2"); // CT Image Storage
  set("0008|0018",
      options.SOPInstanceUIDRoot.empty() ? NewUID() : options.SOPInstanceUIDRoot + "." + std::to_string(k + 1));
  set("0008|0020", id.Date);
  set("0008|0021", id.Date);
  set("0008|0030", id.Time);
  set("0008|0031", id.Time);
  set("0008|0060", options.Modality);
  set("0008|0070", "LinesOfCurvature");
  set("0008|1030", options.StudyDescription);
  set("0008|103e", options.SeriesDescription);
  set("0010|0010", options.PatientName);
  set("0010|0020", options.PatientID);
  set("0018|0015", "COLON");
  set("0018|0050", Format("%.4f", options.SliceThickness > 0.0 ? options.SliceThickness : spacing[2], 0, 0));
  if (!options.PatientPosition.empty())
  {
    set("0018|5100", options.PatientPosition);
  }
  set("0018|0060", "120");
  set("0018|0088", Format("%.4f", spacing[2], 0, 0));
  set("0020|000d", id.Study);
  set("0020|000e", id.Series);
  set("0020|0010", "1");
  set("0020|0011", std::to_string(options.SeriesNumber));
  set("0020|0013", std::to_string(k + 1));
  set("0020|0032", Format("%.6f\\%.6f\\%.6f", position[0], position[1], position[2]));
  set("0020|0037", id.Orientation);
  set("0020|0052", id.Frame);
  set("0020|1041", Format("%.6f", location, 0, 0));
  set("0028|0004", "MONOCHROME2");
  set("0028|0030", Format("%.6f\\%.6f", spacing[1], spacing[0], 0));
  set("0028|1052", std::to_string(options.RescaleIntercept));
  set("0028|1053", "1");
  set("0028|1054", "HU");
}
} // namespace

std::string
WriteCTDicomSeries(const CTImageType * image, const std::string & folder, const DicomSeriesOptions & options)
{
  CheckSeriesImage(image, folder);
  const auto                direction = image->GetDirection();
  const ShortImage::Pointer stored = StoredValues(image, options.RescaleIntercept);
  SeriesIdentity            id;
  id.Study = options.StudyInstanceUID.empty() ? NewUID() : options.StudyInstanceUID;
  id.Series = options.SeriesInstanceUID.empty() ? NewUID() : options.SeriesInstanceUID;
  id.Frame = options.FrameOfReferenceUID.empty() ? NewUID() : options.FrameOfReferenceUID;
  SeriesDateAndTime(options, folder, id.Date, id.Time);
  const auto size = image->GetLargestPossibleRegion().GetSize();
  using DictionaryArray = std::vector<MetaDataDictionary *>;
  std::vector<MetaDataDictionary> dictionaries(size[2]);
  DictionaryArray                 pointers;
  std::vector<std::string>        names;
  // The parent folders are made first; the series itself goes through an AtomicOutputFolder, so that an
  // interrupt (polyp-cad's handler) or a failure removes the unfinished folder.  A series folder carries no
  // manifest (a reader would meet it as a file that is not DICOM): an existing folder must be empty.
  const std::string parent = itksys::SystemTools::GetParentDirectory(folder);
  if (!parent.empty() && !itksys::SystemTools::FileIsDirectory(parent) && !itksys::SystemTools::MakeDirectory(parent))
  {
    itkGenericExceptionMacro(<< folder << ": cannot create the parent folder " << parent);
  }
  OutputFolderOptions seriesFolder;
  seriesFolder.WriteManifest = false;
  AtomicOutputFolder temporary(folder, seriesFolder);
  id.Orientation = Format("%.6f\\%.6f\\%.6f", direction(0, 0), direction(1, 0), direction(2, 0)) + "\\" +
                   Format("%.6f\\%.6f\\%.6f", direction(0, 1), direction(1, 1), direction(2, 1));
  id.Axial = std::abs(std::abs(direction(2, 2)) - 1.0) < 1e-6;
  for (unsigned int k = 0; k < size[2]; ++k)
  {
    MetaDataDictionary & d = dictionaries[k];
    FillSliceDictionary(d, image, k, options, id);
    pointers.push_back(&d);
    char name[32];
    std::snprintf(name, sizeof(name), "/IM%05u.dcm", k + 1);
    names.push_back(temporary.GetTemporaryPath() + name);
  }

  try
  {
    auto io = GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    auto writer = ImageSeriesWriter<ShortImage, Image<short, 2>>::New();
    writer->SetInput(stored);
    writer->SetImageIO(io);
    writer->SetFileNames(names);
    writer->SetMetaDataDictionaryArray(&pointers);
    // GDCM aborts when a slice file cannot be opened: an interrupt waits until the series is written.
    OutputWriteScope writing;
    writer->Update();
  }
  catch (const ExceptionObject & e)
  {
    itkGenericExceptionMacro(<< folder << ": writing the DICOM series failed: " << e.GetDescription());
  }
  temporary.Commit();
  return id.Series;
}

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

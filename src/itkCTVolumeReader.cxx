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
#include "itkCTVolumeReader.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMSeriesFileNames.h"
#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkImageSeriesReader.h"
#include "itksys/SystemTools.hxx"

namespace itk {
namespace LinesOfCurvature {

namespace {
CTImageType::Pointer
ReadFile(const std::string & path)
{
  ImageIOBase::Pointer io = ImageIOFactory::CreateImageIO(path.c_str(), ImageIOFactory::IOFileModeEnum::ReadMode);
  if (io.IsNull())
  {
    itkGenericExceptionMacro(<< path << ": not an image file ITK can read");
  }
  io->SetFileName(path);
  io->ReadImageInformation();
  if (io->GetNumberOfDimensions() != 3 && !(io->GetNumberOfDimensions() == 4 && io->GetDimensions(3) == 1))
  {
    itkGenericExceptionMacro(<< path << ": a " << io->GetNumberOfDimensions()
                             << "-D image; a 3-D volume (or a DICOM series folder) is needed");
  }
  if (io->GetNumberOfComponents() != 1)
  {
    itkGenericExceptionMacro(<< path << ": pixels have " << io->GetNumberOfComponents()
                             << " components; a scalar volume is needed");
  }
  auto reader = ImageFileReader<CTImageType>::New();
  reader->SetFileName(path);
  reader->SetImageIO(io);
  reader->Update();
  return reader->GetOutput();
}

CTImageType::Pointer
ReadDicomFolder(const std::string & folder, const CTReadOptions & options)
{
  auto names = GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(folder);
  const auto & uids = names->GetSeriesUIDs();
  if (uids.empty())
  {
    itkGenericExceptionMacro(<< folder << ": no DICOM series in this folder");
  }
  std::string chosen = options.SeriesUID;
  if (chosen.empty())
  {
    std::size_t most = 0;
    for (const auto & uid : uids)
    {
      const std::size_t n = names->GetFileNames(uid).size();
      if (n > most)
      {
        most = n;
        chosen = uid;
      }
    }
    if (uids.size() > 1 && options.Log != nullptr)
    {
      *options.Log << folder << ": " << uids.size() << " series; reading the one with the most slices (" << most << ")"
                   << std::endl;
    }
  }
  const auto files = names->GetFileNames(chosen);
  if (files.empty())
  {
    itkGenericExceptionMacro(<< folder << ": no series " << chosen << " in this folder");
  }
  auto reader = ImageSeriesReader<CTImageType>::New();
  reader->SetImageIO(GDCMImageIO::New());
  reader->SetFileNames(files);
  reader->Update();
  return reader->GetOutput();
}
} // namespace

CTImageType::Pointer
ReadCTVolume(const std::string & path, const CTReadOptions & options)
{
  if (!itksys::SystemTools::FileExists(path))
  {
    itkGenericExceptionMacro(<< path << ": no such file or folder");
  }
  try
  {
    if (itksys::SystemTools::FileIsDirectory(path))
    {
      return ReadDicomFolder(path, options);
    }
    return ReadFile(path);
  }
  catch (const ExceptionObject & e)
  {
    // Keep ITK's location noise out of the one-line message.
    std::string what = e.GetDescription();
    itkGenericExceptionMacro(<< (what.find(path) == std::string::npos ? path + ": " : std::string()) << what);
  }
}

} // end namespace LinesOfCurvature
} // end namespace itk

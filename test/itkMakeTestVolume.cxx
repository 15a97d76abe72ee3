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
// Writes the small volumes the command-line tests read:
//   itkMakeTestVolume torus OUT.nrrd    torus R 20, r 8 mm (erf edge, -1000 / 0), 1 mm voxels
//   itkMakeTestVolume flat OUT.nrrd     a constant 40 HU volume
//   itkMakeTestVolume slice OUT.nrrd    a 2-D image
//   itkMakeTestVolume vector OUT.nrrd   a 3-D image of 3-vectors
#include "itkAnalyticVolumes.h"
#include "itkImageFileWriter.h"

#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  using namespace itk::LinesOfCurvatureTest;
  if (argc != 3)
  {
    std::cerr << "usage: itkMakeTestVolume torus|flat|slice|vector OUT" << std::endl;
    return 2;
  }
  const std::string kind = argv[1];
  try
  {
    if (kind == "torus" || kind == "flat")
    {
      Grid g;
      g.Size = { { 64, 64, 26 } };
      g.Origin = { { -31.5, -31.5, -12.5 } };
      auto image = Render(Torus({ { 0, 0, 0 } }, 20.0, 8.0), g);
      if (kind == "flat")
      {
        image->FillBuffer(40.0f);
      }
      itk::WriteImage(image, argv[2]);
    }
    else if (kind == "slice")
    {
      auto image = itk::Image<float, 2>::New();
      image->SetRegions(itk::Image<float, 2>::RegionType(itk::Image<float, 2>::SizeType{ { 8, 8 } }));
      image->Allocate();
      image->FillBuffer(1.0f);
      itk::WriteImage(image, argv[2]);
    }
    else if (kind == "vector")
    {
      using VectorImage = itk::Image<itk::Vector<float, 3>, 3>;
      auto image = VectorImage::New();
      image->SetRegions(VectorImage::RegionType(VectorImage::SizeType{ { 8, 8, 8 } }));
      image->Allocate();
      image->FillBuffer(itk::Vector<float, 3>(1.0f));
      itk::WriteImage(image, argv[2]);
    }
    else
    {
      std::cerr << "unknown kind " << kind << std::endl;
      return 2;
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}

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
// and the doubtful inputs of the input-check tests, made from a volume IN:
//   itkMakeTestVolume nan IN OUT X Y Z        one voxel NaN, the one nearest to (X, Y, Z) mm
//   itkMakeTestVolume metal IN OUT X Y Z      a 4 mm cube of 32767 HU centred on (X, Y, Z) mm
//   itkMakeTestVolume slices IN OUT N         the first N slices only
//   itkMakeTestVolume unrescaled IN OUT       the values + 1024 (stored values without their rescale)
//   itkMakeTestVolume constant IN OUT HU      every voxel HU
#include "itkAnalyticVolumes.h"
#include "itkExtractImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  using namespace itk::LinesOfCurvatureTest;
  const std::string kind = argc > 1 ? argv[1] : "";
  const bool        derived =
    kind == "nan" || kind == "metal" || kind == "slices" || kind == "unrescaled" || kind == "constant";
  if (argc != 3 && !derived)
  {
    std::cerr << "usage: itkMakeTestVolume torus|flat|slice|vector OUT, or nan|metal IN OUT X Y Z, slices IN OUT N, "
                 "unrescaled IN OUT, constant IN OUT HU"
              << std::endl;
    return 2;
  }
  try
  {
    if (derived)
    {
      auto                      image = itk::ReadImage<ImageType>(argv[2]);
      const std::string         out = argv[3];
      ImageType::PointType      p;
      ImageType::IndexType      index;
      const ImageType::SizeType size = image->GetLargestPossibleRegion().GetSize();
      if ((kind == "nan" || kind == "metal") && argc == 7)
      {
        for (unsigned int a = 0; a < 3; ++a)
        {
          p[a] = std::atof(argv[4 + a]);
        }
        if (!image->TransformPhysicalPointToIndex(p, index))
        {
          std::cerr << "the point lies outside the volume" << std::endl;
          return 1;
        }
        if (kind == "nan")
        {
          image->SetPixel(index, std::numeric_limits<float>::quiet_NaN());
        }
        else
        {
          for (long k = -4; k <= 4; ++k)
            for (long j = -4; j <= 4; ++j)
              for (long i = -4; i <= 4; ++i)
              {
                ImageType::IndexType q = index;
                q[0] += i;
                q[1] += j;
                q[2] += k;
                ImageType::PointType x;
                image->TransformIndexToPhysicalPoint(q, x);
                bool inside = image->GetLargestPossibleRegion().IsInside(q);
                for (unsigned int a = 0; a < 3 && inside; ++a)
                {
                  inside = std::abs(x[a] - p[a]) <= 2.0;
                }
                if (inside)
                {
                  image->SetPixel(q, 32767.0f);
                }
              }
        }
        itk::WriteImage(image, out);
      }
      else if (kind == "slices" && argc == 5)
      {
        auto region = image->GetLargestPossibleRegion();
        region.SetSize(2, std::min<itk::SizeValueType>(size[2], std::atol(argv[4])));
        auto extract = itk::ExtractImageFilter<ImageType, ImageType>::New();
        extract->SetInput(image);
        extract->SetExtractionRegion(region);
        extract->SetDirectionCollapseToIdentity();
        extract->Update();
        itk::WriteImage(extract->GetOutput(), out);
      }
      else if ((kind == "unrescaled" && argc == 4) || (kind == "constant" && argc == 5))
      {
        float * v = image->GetBufferPointer();
        for (std::size_t i = 0; i < image->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
        {
          v[i] = kind == "constant" ? static_cast<float>(std::atof(argv[4])) : v[i] + 1024.0f;
        }
        itk::WriteImage(image, out);
      }
      else
      {
        std::cerr << "wrong arguments for " << kind << std::endl;
        return 2;
      }
    }
    else if (kind == "torus" || kind == "flat")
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

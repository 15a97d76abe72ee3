// Uses the installed curvature library alone: the curvature filter on a blurred sphere.
#include "itkPrincipalCurvatureImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <cmath>
#include <iostream>

int
main()
{
  using ImageType = itk::Image<float, 3>;
  auto image = ImageType::New();
  image->SetRegions(ImageType::RegionType(ImageType::SizeType{ { 32, 32, 32 } }));
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto   i = it.GetIndex();
    const double r =
      std::sqrt((i[0] - 15.5) * (i[0] - 15.5) + (i[1] - 15.5) * (i[1] - 15.5) + (i[2] - 15.5) * (i[2] - 15.5));
    it.Set(static_cast<float>(-1000.0 * 0.5 * std::erfc((8.0 - r) / std::sqrt(2.0))));
  }
  auto filter = itk::PrincipalCurvatureImageFilter<ImageType>::New();
  filter->SetInput(image);
  filter->SetSigma(1.0);
  filter->Update();
  const auto k = filter->GetOutput()->GetPixel({ { 24, 16, 16 } }); // 8.5 mm from the centre
  std::cout << "k1 " << k[0] << " k2 " << k[1] << " (expected about " << 1.0 / 8.5 << ")" << std::endl;
  return std::abs(k[0] - 1.0 / 8.5) < 0.01 && std::abs(k[1] - 1.0 / 8.5) < 0.01 ? 0 : 1;
}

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
// Timing of the electronic cleansing on a 512 x 512 x 300 scan (0.77 x 0.77 x 1.6 mm): the phantom with 20 mm of
// tagged fluid pooled on its dependent wall, or a scan given on the command line (DICOM folder or NRRD).  Times the
// lumen segmentation once and the cleansing three times with one and with all threads, checks that every run gives
// the same volume voxel for voxel, and prints the figures.  A measurement, not a test (the bar is 3 s on 2 cores).
// Usage: itkElectronicCleansingBenchmark [SCAN [CLEANSED.nrrd]] (the second writes the cleansed volume, to look at)
#include "itkCTVolumeReader.h"
#include "itkColonLumenSegmentation.h"
#include "itkColonPhantomImageSource.h"
#include "itkElectronicCleansing.h"
#include "itkImageFileWriter.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <vector>

int
main(int argc, char * argv[])
{
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  namespace loc = itk::LinesOfCurvature;
  try
  {
    loc::CTImageType::Pointer image;
    if (argc > 1)
    {
      image = loc::ReadCTVolume(argv[1]);
    }
    else
    {
      using Source = itk::ColonPhantomImageSource<loc::CTImageType>;
      auto             source = Source::New();
      Source::SizeType size{ { 512, 512, 300 } };
      source->SetSize(size);
      source->SetSeed(1);
      source->SetFluidDepth(20.0);
      source->Update();
      image = source->GetOutput();
    }
    const auto t0 = Clock::now();
    const auto lumen = loc::SegmentColonLumen(image);
    const auto t1 = Clock::now();
    std::cout << "scan " << image->GetLargestPossibleRegion().GetSize() << ", lumen " << lumen.LumenVoxels
              << " voxels in " << seconds(t1 - t0) << " s\n";
    const unsigned int all = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
    std::vector<float> first;
    bool               same = true;
    for (const unsigned int threads : { 1u, all })
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
      std::vector<double> times;
      for (int run = 0; run < 3; ++run)
      {
        const auto a = Clock::now();
        const auto result = loc::CleanseTaggedMaterial(image, lumen.Mask);
        times.push_back(seconds(Clock::now() - a));
        const float * v = result.Image->GetBufferPointer();
        const auto    n = result.Image->GetLargestPossibleRegion().GetNumberOfPixels();
        if (first.empty())
        {
          first.assign(v, v + n);
          std::cout << loc::DescribeCleansing(result);
          if (argc > 2)
          {
            auto writer = itk::ImageFileWriter<loc::CTImageType>::New();
            writer->SetInput(result.Image);
            writer->SetFileName(argv[2]);
            writer->Update();
          }
        }
        else
        {
          same = same && std::equal(first.begin(), first.end(), v);
        }
      }
      std::sort(times.begin(), times.end());
      std::cout << "cleansing, " << threads << " thread(s): median " << times[1] << " s (min " << times[0] << ", max "
                << times[2] << ")\n";
    }
    std::cout << "identical for 1 and " << all << " threads: " << (same ? "yes" : "NO") << "\n";
    return same ? 0 : 1;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "itkElectronicCleansingBenchmark: " << e.GetDescription() << std::endl;
    return 1;
  }
}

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
// Timing of the phantom: a 512 x 512 x 300 scan at 0.77 x 0.77 x 1.6 mm generated, written as a DICOM
// series and read back.  A measurement, not a test: it prints the times (the bar for generating and
// writing is 20 s on 2 cores).  Usage: itkColonPhantomBenchmark [OUTDIR] [threads]
#include "itkCTVolumeReader.h"
#include "itkColonPhantomImageSource.h"
#include "itkDicomSeriesWriter.h"
#include "itkMultiThreaderBase.h"
#include "itksys/SystemTools.hxx"

#include <chrono>
#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  using Clock = std::chrono::steady_clock;
  const std::string folder = argc > 1 ? argv[1] : "phantom-benchmark-dicom";
  if (argc > 2)
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(std::atoi(argv[2]));
  }
  try
  {
    using Source = itk::ColonPhantomImageSource<itk::LinesOfCurvature::CTImageType>;
    auto             source = Source::New();
    Source::SizeType size{ { 512, 512, 300 } };
    source->SetSize(size);
    source->SetSeed(1);
    const auto t0 = Clock::now();
    source->Update();
    const auto t1 = Clock::now();
    itk::LinesOfCurvature::WriteCTDicomSeries(source->GetOutput(), folder);
    const auto t2 = Clock::now();
    auto       back = itk::LinesOfCurvature::ReadCTVolume(folder);
    const auto t3 = Clock::now();
    auto       seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
    std::cout << "phantom 512 x 512 x 300 (" << source->GetModel().GetPolyps().size() << " polyps), "
              << itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads() << " threads\n"
              << "  generate:        " << seconds(t1 - t0) << " s\n"
              << "  write DICOM:     " << seconds(t2 - t1) << " s (300 files)\n"
              << "  generate+write:  " << seconds(t2 - t0) << " s (bar 20 s)\n"
              << "  read DICOM back: " << seconds(t3 - t2) << " s, " << back->GetLargestPossibleRegion().GetSize()
              << "\n";
    itksys::SystemTools::RemoveADirectory(folder);
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "itkColonPhantomBenchmark: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}

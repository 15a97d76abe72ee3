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
// The image IO the tests read and write through itk::ImageFileReader / Writer (NRRD, MetaImage, NIfTI, DICOM),
// registered when the test programs start.  A program built against an installed ITK gets them from ITK's
// factory register manager (ITK_IO_FACTORY_REGISTER_MANAGER, set by UseITK); inside an ITK source tree a
// GoogleTest driver has no such manager, so the drivers register the modules of the tests' TEST_DEPENDS here.
#ifndef ITK_IO_FACTORY_REGISTER_MANAGER
#  include "itkGDCMImageIOFactory.h"
#  include "itkMetaImageIOFactory.h"
#  include "itkNiftiImageIOFactory.h"
#  include "itkNrrdImageIOFactory.h"

namespace {
const bool ImageIOFactoriesRegistered = [] {
  itk::NrrdImageIOFactory::RegisterOneFactory();
  itk::MetaImageIOFactory::RegisterOneFactory();
  itk::NiftiImageIOFactory::RegisterOneFactory();
  itk::GDCMImageIOFactory::RegisterOneFactory();
  return true;
}();
} // namespace
#endif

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
// Force-included (-include) by the clang builds (sanitizers, fuzzing) only.  Debian's ITK 5.2 headers were
// generated for GCC: itk_compiler_detection.h stops with "Unsupported compiler" under clang.  Clang
// implements everything that file detects for a recent GCC, so it is included once here as if by GCC 12
// (its include guard then keeps ITK's own inclusion from running again).
#ifndef itkClangCompilerDetection_h
#define itkClangCompilerDetection_h
#if defined(__cplusplus) && defined(__clang__) && __has_include(<itk_compiler_detection.h>)
#  pragma clang diagnostic push
#  pragma clang diagnostic ignored "-Wbuiltin-macro-redefined"
#  pragma push_macro("__clang__")
#  pragma push_macro("__GNUC__")
#  pragma push_macro("__GNUC_MINOR__")
#  undef __clang__
#  undef __GNUC__
#  undef __GNUC_MINOR__
#  define __GNUC__ 12
#  define __GNUC_MINOR__ 2
#  include <itk_compiler_detection.h>
#  pragma pop_macro("__GNUC_MINOR__")
#  pragma pop_macro("__GNUC__")
#  pragma pop_macro("__clang__")
#  pragma clang diagnostic pop
#endif
#endif

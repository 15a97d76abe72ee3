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
#ifndef itkMemoryBudget_h
#define itkMemoryBudget_h

#include "LinesOfCurvatureExport.h"

#include <cstdint>
#include <string>

namespace itk {
namespace LinesOfCurvature {
inline namespace Resources {

/** \brief The process-wide memory budget that volume-sized allocations are checked against.
 *
 * A CAD run is fed whatever the scanner exports, often unattended: a scan (or a damaged header) that
 * declares more voxels than the machine can hold must be refused with a clear message before its buffers
 * are allocated, rather than the process being killed by the operating system.  The stages that allocate
 * buffers of the size of the volume (the volume reader, the phantom source, the curvature filter, the
 * candidate detector, lumen segmentation and the CAD pipeline) estimate what they are about to hold
 * (bytes per voxel times voxels, including the input they keep) and call CheckMemoryBudget() first.
 *
 * The budget is an estimate of peak use per stage, not an accounting of every allocation: small buffers
 * (candidate lists, patches of 16 mm, streamlines) are not counted.  Default: half of the machine's
 * physical memory (4 GiB when that cannot be found); `polyp-cad --max-memory SIZE` sets it. */

/** Physical memory of the machine in bytes (sysconf), 0 when unknown. */
LinesOfCurvature_EXPORT std::uint64_t
                        PhysicalMemoryBytes();

/** Half of PhysicalMemoryBytes(), or 4 GiB when that is unknown. */
LinesOfCurvature_EXPORT std::uint64_t
                        DefaultMemoryBudget();

/** Sets the budget in bytes for the whole process (thread-safe); 0 restores the default. */
LinesOfCurvature_EXPORT void
SetMemoryBudget(std::uint64_t bytes);

/** The budget in bytes. */
LinesOfCurvature_EXPORT std::uint64_t
                        GetMemoryBudget();

/** Throws itk::ExceptionObject with a one-line message ("<what> needs about N MB, more than the memory
 * budget of M MB (--max-memory)") when `bytes` exceeds the budget.  `bytes` is a double so that a product
 * of huge declared sizes cannot overflow before it is compared. */
LinesOfCurvature_EXPORT void
CheckMemoryBudget(double bytes, const std::string & what);

/** Parses a size: a number with an optional unit K, M, G or T (binary: KiB ... TiB, case-insensitive,
 * an optional trailing "B"); a plain number is MiB.  E.g. "4G", "512M", "1.5g", "2048".  Throws
 * itk::ExceptionObject on anything else, on zero and on more than 2^60 bytes. */
LinesOfCurvature_EXPORT std::uint64_t
                        ParseMemorySize(const std::string & text);

} // end namespace Resources
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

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
#include "itkMemoryBudget.h"
#include "itkMacro.h"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <unistd.h>

namespace itk {
namespace LinesOfCurvature {
inline namespace Resources {

namespace {
std::atomic<std::uint64_t> budget{ 0 }; // 0: the default
constexpr double           MiB = 1024.0 * 1024.0;
} // namespace

std::uint64_t
PhysicalMemoryBytes()
{
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0)
  {
    return 0;
  }
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
}

std::uint64_t
DefaultMemoryBudget()
{
  const std::uint64_t physical = PhysicalMemoryBytes();
  return physical > 0 ? physical / 2 : (std::uint64_t{ 4 } << 30);
}

void
SetMemoryBudget(std::uint64_t bytes)
{
  budget.store(bytes);
}

std::uint64_t
GetMemoryBudget()
{
  const std::uint64_t b = budget.load();
  return b > 0 ? b : DefaultMemoryBudget();
}

void
CheckMemoryBudget(double bytes, const std::string & what)
{
  const double limit = static_cast<double>(GetMemoryBudget());
  if (!(bytes <= limit)) // NaN refused too
  {
    itkGenericExceptionMacro(<< what << " needs about " << std::ceil(bytes / MiB)
                             << " MB, more than the memory budget of " << std::floor(limit / MiB)
                             << " MB (raise it with --max-memory SIZE)");
  }
}

std::uint64_t
ParseMemorySize(const std::string & text)
{
  char * end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  double       unit = MiB;
  std::string  rest = end != nullptr ? std::string(end) : std::string();
  if (!rest.empty())
  {
    switch (std::toupper(static_cast<unsigned char>(rest[0])))
    {
      case 'K':
        unit = 1024.0;
        break;
      case 'M':
        unit = MiB;
        break;
      case 'G':
        unit = 1024.0 * MiB;
        break;
      case 'T':
        unit = 1024.0 * 1024.0 * MiB;
        break;
      default:
        unit = 0.0;
    }
    rest.erase(0, 1);
    if (rest == "B" || rest == "b" || rest == "iB" || rest == "ib")
    {
      rest.clear();
    }
  }
  const double bytes = value * unit;
  if (text.empty() || end == text.c_str() || errno == ERANGE || !rest.empty() || !std::isfinite(value) ||
      !(unit > 0.0) || !(bytes >= 1.0) || bytes > std::ldexp(1.0, 60))
  {
    itkGenericExceptionMacro(<< "memory size '" << text
                             << "': expected a positive size such as 4G, 512M or 2048 (MB), at most 1 EiB");
  }
  return static_cast<std::uint64_t>(bytes);
}

} // end namespace Resources
} // end namespace LinesOfCurvature
} // end namespace itk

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
// A main() for the fuzz harnesses without libFuzzer: runs LLVMFuzzerTestOneInput once on every file named
// on the command line (a folder: on every file in it, sorted).  The regression tests replay committed
// inputs with it in every build (GCC, and clang with the sanitizers).  As under libFuzzer's
// -malloc_limit_mb, a single allocation above 1 GiB is a failure (the process aborts with a message):
// inputs that once made the reader allocate gigabytes stay caught in every build.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size);

void *
operator new(std::size_t size)
{
  if (size > (std::size_t{ 1 } << 30))
  {
    std::fprintf(stderr, "replay: an allocation of %zu bytes (more than 1 GiB)\n", size);
    std::abort();
  }
  if (void * p = std::malloc(size > 0 ? size : 1))
  {
    return p;
  }
  throw std::bad_alloc();
}

// The nothrow form (std::stable_sort's temporary buffer) must come from the same allocator as the rest:
// AddressSanitizer reports a buffer from its own operator new freed by the delete above.
void *
operator new(std::size_t size, const std::nothrow_t &) noexcept
{
  if (size > (std::size_t{ 1 } << 30))
  {
    std::fprintf(stderr, "replay: an allocation of %zu bytes (more than 1 GiB)\n", size);
    std::abort();
  }
  return std::malloc(size > 0 ? size : 1);
}

void
operator delete(void * p) noexcept
{
  std::free(p);
}

void
operator delete(void * p, const std::nothrow_t &) noexcept
{
  std::free(p);
}

void
operator delete(void * p, std::size_t) noexcept
{
  std::free(p);
}

int
main(int argc, char * argv[])
{
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a)
  {
    std::error_code error;
    if (std::filesystem::is_directory(argv[a], error))
    {
      for (const auto & entry : std::filesystem::directory_iterator(argv[a]))
      {
        if (entry.is_regular_file())
        {
          files.push_back(entry.path().string());
        }
      }
    }
    else
    {
      files.emplace_back(argv[a]);
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto & f : files)
  {
    std::ifstream in(f, std::ios::binary);
    if (!in)
    {
      std::cerr << f << ": cannot open" << std::endl;
      return 1;
    }
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::cout << f << " (" << bytes.size() << " bytes)" << std::endl;
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size());
  }
  std::cout << files.size() << " input(s) replayed" << std::endl;
  return 0;
}

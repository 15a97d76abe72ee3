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
// Hardening (issue 9): the memory budget and its checks in the reader, the removal of unfinished outputs
// on an interrupt, the output policy (manifests, foreign files, stale temporaries), the bound on the
// projection march, the DICOM checks and the child process GDCM reads in, and a truth.json defect found by
// fuzzing.
#include "itkCTVolumeReader.h"
#include "itkDicomFileCheck.h"
#include "itkDicomSeriesWriter.h"
#include "itkGaussianDerivativeField.h"
#include "itkImageFileWriter.h"
#include "itkIsoSurfaceEvaluator.h"
#include "itkIsolatedProcess.h"
#include "itkAtomicOutputFolder.h"
#include "itkMemoryBudget.h"
#include "itkOutputFolderPolicy.h"
#include "itkPolypStudy.h"
#include "itk_zlib.h"
#include "itkMultiThreaderBase.h"

#include "gtest/gtest.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

using namespace itk::LinesOfCurvature;
namespace fs = std::filesystem;

namespace {
fs::path
Scratch(const std::string & name)
{
  const fs::path  p = fs::temp_directory_path() / ("loc-hardening-" + std::to_string(::getpid()) + "-" + name);
  std::error_code error;
  fs::remove_all(p, error);
  fs::create_directories(p);
  return p;
}

CTImageType::Pointer
SmallVolume()
{
  auto                  image = CTImageType::New();
  CTImageType::SizeType size = { { 32, 24, 8 } };
  image->SetRegions(size);
  image->Allocate();
  image->FillBuffer(-500.0f);
  return image;
}

/** Restores the default budget when a test ends. */
struct BudgetGuard
{
  ~BudgetGuard() { SetMemoryBudget(0); }
};
/** An explicit VR little endian element with a 2-byte length (short VRs) or 4-byte length (OB, SQ ...). */
std::string
Element(std::uint16_t       group,
        std::uint16_t       element,
        const char *        vr,
        const std::string & value,
        bool                longForm,
        std::uint32_t       declared = 0xFFFFFFFEu)
{
  std::string       e;
  const std::size_t n = declared == 0xFFFFFFFEu ? value.size() : declared;
  auto              u16 = [&e](std::uint32_t v) {
    e += static_cast<char>(v & 0xFF);
    e += static_cast<char>((v >> 8) & 0xFF);
  };
  u16(group);
  u16(element);
  e += vr;
  if (longForm)
  {
    u16(0);
    u16(static_cast<std::uint32_t>(n & 0xFFFF));
    u16(static_cast<std::uint32_t>(n >> 16));
  }
  else
  {
    u16(static_cast<std::uint32_t>(n));
  }
  return e + value;
}

/** A Part-10 file: preamble, "DICM", a meta group naming `transferSyntax`, then `dataSet` as given. */
std::string
Part10(const std::string & transferSyntax, const std::string & dataSet)
{
  std::string uid = transferSyntax;
  if (uid.size() % 2 != 0)
  {
    uid += '\0';
  }
  return std::string(128, '\0') + "DICM" + Element(0x0002, 0x0010, "UI", uid, false) + dataSet;
}

/** Raw deflate (no zlib header), as the deflated transfer syntax stores the data set. */
std::string
Deflate(const std::string & data)
{
  z_stream stream{};
  EXPECT_EQ(deflateInit2(&stream, 9, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&stream, static_cast<uLong>(data.size())), '\0');
  stream.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(data.data()));
  stream.avail_in = static_cast<uInt>(data.size());
  stream.next_out = reinterpret_cast<Bytef *>(&out[0]);
  stream.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&stream, Z_FINISH), Z_STREAM_END);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

bool
Fits(const fs::path & dir, const std::string & name, const std::string & bytes, std::string & problem)
{
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << bytes;
  problem.clear();
  return DicomElementLengthsFit(file.string(), problem);
}
} // namespace

TEST(MemoryBudget, ParsesSizes)
{
  EXPECT_EQ(ParseMemorySize("4G"), std::uint64_t{ 4 } << 30);
  EXPECT_EQ(ParseMemorySize("512M"), std::uint64_t{ 512 } << 20);
  EXPECT_EQ(ParseMemorySize("512mb"), std::uint64_t{ 512 } << 20);
  EXPECT_EQ(ParseMemorySize("2048"), std::uint64_t{ 2048 } << 20);
  EXPECT_EQ(ParseMemorySize("1.5g"), std::uint64_t{ 3 } << 29);
  EXPECT_EQ(ParseMemorySize("100KiB"), std::uint64_t{ 102400 });
  EXPECT_EQ(ParseMemorySize("2T"), std::uint64_t{ 2 } << 40);
  for (const char * bad : { "", "lots", "0", "-1", "4X", "4GG", "inf", "nan", "1e30G", "G", " " })
  {
    EXPECT_THROW(ParseMemorySize(bad), itk::ExceptionObject) << bad;
  }
}

TEST(MemoryBudget, DefaultIsHalfThePhysicalMemory)
{
  BudgetGuard guard;
  SetMemoryBudget(0);
  const std::uint64_t physical = PhysicalMemoryBytes();
  ASSERT_GT(physical, std::uint64_t{ 0 });
  EXPECT_EQ(GetMemoryBudget(), physical / 2);
  SetMemoryBudget(12345);
  EXPECT_EQ(GetMemoryBudget(), 12345u);
}

TEST(MemoryBudget, CheckRefusesMoreThanTheBudget)
{
  BudgetGuard guard;
  SetMemoryBudget(std::uint64_t{ 10 } << 20);
  EXPECT_NO_THROW(CheckMemoryBudget(9.0 * 1024 * 1024, "a buffer"));
  EXPECT_NO_THROW(CheckMemoryBudget(10.0 * 1024 * 1024, "a buffer"));
  try
  {
    CheckMemoryBudget(11.0 * 1024 * 1024, "a buffer");
    FAIL() << "11 MB passed a 10 MB budget";
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string m = e.GetDescription();
    EXPECT_NE(m.find("a buffer needs about 11 MB, more than the memory budget of 10 MB"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_THROW(CheckMemoryBudget(std::numeric_limits<double>::quiet_NaN(), "NaN"), itk::ExceptionObject);
  EXPECT_THROW(CheckMemoryBudget(std::numeric_limits<double>::infinity(), "inf"), itk::ExceptionObject);
}

TEST(MemoryBudget, ReaderRefusesAVolumeAboveTheBudget)
{
  BudgetGuard    guard;
  const fs::path dir = Scratch("reader");
  const auto     image = SmallVolume(); // 6144 voxels
  const auto     nrrd = (dir / "v.nrrd").string();
  auto           writer = itk::ImageFileWriter<CTImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(nrrd);
  writer->Update();
  WriteCTDicomSeries(image, (dir / "dicom").string());

  // Within the budget both read; below what they need (float volume + the file's pixels, or the slices
  // and the volume: 8 bytes per voxel, 48 KiB) both are refused with a message naming the budget.
  SetMemoryBudget(1 << 20);
  EXPECT_EQ(ReadCTVolume(nrrd)->GetLargestPossibleRegion().GetNumberOfPixels(), 6144u);
  EXPECT_EQ(ReadCTVolume((dir / "dicom").string())->GetLargestPossibleRegion().GetNumberOfPixels(), 6144u);
  SetMemoryBudget(40 << 10);
  for (const auto & path : { nrrd, (dir / "dicom").string() })
  {
    try
    {
      ReadCTVolume(path);
      FAIL() << path << " read within a 40 KiB budget";
    }
    catch (const itk::ExceptionObject & e)
    {
      EXPECT_NE(std::string(e.GetDescription()).find("memory budget"), std::string::npos) << e.GetDescription();
    }
  }
  fs::remove_all(dir);
}

TEST(UncommittedOutputs, CommittedOutputsStayAndOthersGo)
{
  const fs::path dir = Scratch("commit");
  {
    AtomicOutputFolder folder((dir / "done").string());
    WriteTextFileAtomically(folder.File("a.txt"), "a");
    folder.Commit();
  }
  EXPECT_TRUE(fs::exists(dir / "done" / "a.txt"));
  // In a child process: RemoveUncommittedOutputs closes the registry for the rest of the process.
  EXPECT_EXIT(
    {
      AtomicOutputFolder folder((dir / "open").string());
      WriteTextFileAtomically(folder.File("b.txt"), "b");
      AtomicFileWriter file((dir / "single.txt").string());
      std::ofstream(file.GetTemporaryPath()) << "partial";
      const bool present = fs::exists(folder.GetTemporaryPath()) && fs::exists(file.GetTemporaryPath());
      const auto removed = RemoveUncommittedOutputs();
      const bool gone = !fs::exists(folder.GetTemporaryPath()) && !fs::exists(file.GetTemporaryPath());
      bool       refused = false;
      try
      {
        folder.Commit();
      }
      catch (const itk::ExceptionObject &)
      {
        refused = true;
      }
      ::_exit(present && removed == 2 && gone && refused && !fs::exists(dir / "open") ? 0 : 1);
    },
    ::testing::ExitedWithCode(0),
    "");
  EXPECT_TRUE(fs::exists(dir / "done" / "a.txt"));
  fs::remove_all(dir);
}

TEST(UncommittedOutputs, RemovalWaitsForWritesInProgress)
{
  const fs::path dir = Scratch("scope");
  // In a child process (the removal ends the process's outputs for good): a thread writes 20 files into a
  // temporary folder inside an OutputWriteScope; the removal, started while it writes, waits for it, so the
  // writer never finds its folder gone, and then removes the folder.
  EXPECT_EXIT(
    {
      AtomicOutputFolder folder((dir / "series").string());
      std::atomic<bool>  started{ false };
      std::atomic<int>   written{ 0 };
      bool               failed = false;
      std::thread        writer([&] {
        OutputWriteScope scope;
        started = true;
        for (int i = 0; i < 20; ++i)
        {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
          std::ofstream out(folder.File("slice" + std::to_string(i)));
          out << i;
          failed = failed || !out;
          ++written;
        }
      });
      while (!started)
      {
        std::this_thread::yield();
      }
      RemoveUncommittedOutputs();
      const int  atRemoval = written;
      const bool gone = !fs::exists(folder.GetTemporaryPath()) && !fs::exists(folder.GetTemporaryPath() + ".removing");
      writer.join();
      ::_exit(atRemoval == 20 && !failed && gone && !fs::exists(dir / "series") ? 0 : 1);
    },
    ::testing::ExitedWithCode(0),
    "");
  fs::remove_all(dir);
}

TEST(DicomFileCheck, ElementsThatDoNotFitAreRefusedInEveryEncoding)
{
  const fs::path    dir = Scratch("dicomcheck");
  const std::string explicitLE = "1.2.840.10008.1.2.1", deflated = "1.2.840.10008.1.2.1.99";
  // A data set: patient name, then pixel data (OW) whose value is there, or declared as 3 GB.
  const std::string name = Element(0x0010, 0x0010, "PN", "DOE^JANE", false);
  const std::string pixels(64, '\x11');
  const std::string good = name + Element(0x7FE0, 0x0010, "OW", pixels, true);
  const std::string huge = name + Element(0x7FE0, 0x0010, "OW", pixels, true, 3000000000u);
  std::string       problem;

  EXPECT_TRUE(Fits(dir, "good.dcm", Part10(explicitLE, good), problem)) << problem;
  EXPECT_FALSE(Fits(dir, "huge.dcm", Part10(explicitLE, huge), problem));
  EXPECT_NE(problem.find("(7fe0,0010)"), std::string::npos) << problem;

  // A sequence in the file meta group (GDCM asserts on one): refused, with and without the preamble.
  const std::string metaSequence = Element(0x0002, 0x0000, "SQ", "", true) +
                                   Element(0x0002, 0x0010, "UI", explicitLE + std::string(1, '\0'), false) + good;
  EXPECT_FALSE(Fits(dir, "meta-sq.dcm", std::string(128, '\0') + "DICM" + metaSequence, problem));
  EXPECT_NE(problem.find("(0002,0000) is a sequence"), std::string::npos) << problem;
  EXPECT_FALSE(Fits(dir, "meta-sq-bare.dcm", metaSequence, problem));
  EXPECT_NE(problem.find("is a sequence"), std::string::npos) << problem;

  // Deflated: the same data sets inside a raw deflate stream.
  EXPECT_TRUE(Fits(dir, "good-deflated.dcm", Part10(deflated, Deflate(good)), problem)) << problem;
  EXPECT_FALSE(Fits(dir, "huge-deflated.dcm", Part10(deflated, Deflate(huge)), problem));
  EXPECT_NE(problem.find("inflated data set"), std::string::npos) << problem;
  EXPECT_NE(problem.find("(7fe0,0010)"), std::string::npos) << problem;
  // A stream that is not deflate data, and one cut off half way.
  EXPECT_FALSE(Fits(dir, "garbage-deflated.dcm", Part10(deflated, std::string(200, '\xff')), problem));
  EXPECT_NE(problem.find("does not inflate"), std::string::npos) << problem;
  const std::string stream = Deflate(good + good + good);
  EXPECT_FALSE(Fits(dir, "cut-deflated.dcm", Part10(deflated, stream.substr(0, stream.size() / 2)), problem));
  EXPECT_NE(problem.find("cut off"), std::string::npos) << problem;
  {
    // A deflate bomb: 64 MB of zeros in a pixel element, inflating beyond a 16 MB budget.
    BudgetGuard       guard;
    const std::string zeros(64u << 20, '\0');
    const std::string bomb = Part10(deflated, Deflate(name + Element(0x7FE0, 0x0010, "OW", zeros, true)));
    EXPECT_LT(bomb.size(), 1u << 20);
    SetMemoryBudget(16u << 20);
    EXPECT_FALSE(Fits(dir, "bomb-deflated.dcm", bomb, problem));
    EXPECT_NE(problem.find("memory budget"), std::string::npos) << problem;
  }
  fs::remove_all(dir);
}

TEST(DicomFileCheck, PixelDataShorterThanTheImageIsRefused)
{
  // Found by fuzzing: GDCM copies Rows x Columns x BitsAllocated / 8 bytes out of native pixel data of any
  // length (a heap over-read).  266 x 12 pixels of 16 bits need 6384 bytes.
  const fs::path    dir = Scratch("pixellength");
  const std::string explicitLE = "1.2.840.10008.1.2.1";
  auto              us = [](std::uint16_t element, std::uint16_t value) {
    return Element(
      0x0028, element, "US", std::string{ static_cast<char>(value & 0xFF), static_cast<char>(value >> 8) }, false);
  };
  const std::string header = us(0x0002, 1) + us(0x0010, 266) + us(0x0011, 12) + us(0x0100, 16);
  std::string       problem;
  EXPECT_TRUE(Fits(dir,
                   "whole.dcm",
                   Part10(explicitLE, header + Element(0x7FE0, 0x0010, "OW", std::string(6384, '\1'), true)),
                   problem))
    << problem;
  EXPECT_FALSE(Fits(dir,
                    "short.dcm",
                    Part10(explicitLE, header + Element(0x7FE0, 0x0010, "OW", std::string(240, '\1'), true)),
                    problem));
  EXPECT_NE(problem.find("the pixel data holds 240 bytes"), std::string::npos) << problem;
  EXPECT_NE(problem.find("need 6384"), std::string::npos) << problem;
  // Three frames need three times as much.
  const std::string frames = Element(0x0028, 0x0008, "IS", "3 ", false);
  EXPECT_FALSE(Fits(dir,
                    "frames.dcm",
                    Part10(explicitLE, frames + header + Element(0x7FE0, 0x0010, "OW", std::string(6384, '\1'), true)),
                    problem));
  EXPECT_NE(problem.find("need 19152"), std::string::npos) << problem;
  fs::remove_all(dir);
}

TEST(IsolatedProcess, AnAbortEndsTheChildNotTheCaller)
{
  ASSERT_TRUE(IsolationAvailable());
  SharedMemoryBlock block(sizeof(int));
  auto *            value = static_cast<int *>(block.Data());
  EXPECT_EQ(*value, 0);

  // Done: what the child wrote into shared memory is seen here.
  auto done = RunIsolated([value] { *value = 42; });
  EXPECT_TRUE(done.Completed);
  EXPECT_FALSE(done.Failed);
  EXPECT_EQ(*value, 42);

  // Threw: the message comes back.
  auto threw = RunIsolated([] { itkGenericExceptionMacro(<< "a refusal with a reason"); });
  EXPECT_TRUE(threw.Completed);
  EXPECT_TRUE(threw.Failed);
  EXPECT_NE(threw.Message.find("a refusal with a reason"), std::string::npos) << threw.Message;

  // Aborted (as GDCM's assertions do): the caller goes on, told which signal ended the child.
  auto aborted = RunIsolated([value] {
    *value = 7;
    std::abort();
  });
  EXPECT_FALSE(aborted.Completed);
  EXPECT_EQ(aborted.Signal, SIGABRT);
  EXPECT_NE(aborted.Message.find("signal"), std::string::npos) << aborted.Message;
  EXPECT_EQ(*value, 7);

  // Left early: not done.
  auto left = RunIsolated([] { ::_exit(3); });
  EXPECT_FALSE(left.Completed);
  EXPECT_EQ(left.Signal, 0);
  EXPECT_NE(left.Message.find("status 3"), std::string::npos) << left.Message;
}

TEST(IsolatedProcess, AChildWithoutProgressIsKilled)
{
  ASSERT_TRUE(IsolationAvailable());
  // Stuck (a library looping on a file): killed after 0.3 s without a heartbeat.
  const auto start = std::chrono::steady_clock::now();
  auto       stuck = RunIsolated(
    [] {
      IsolatedHeartbeat();
      while (true)
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    },
    0.3);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(stuck.Completed);
  EXPECT_TRUE(stuck.TimedOut);
  EXPECT_EQ(stuck.Signal, SIGKILL);
  EXPECT_NE(stuck.Message.find("without progress"), std::string::npos) << stuck.Message;
  EXPECT_GE(waited, 0.3);
  EXPECT_LT(waited, 30.0); // bounded (the exact time depends on the machine's load)

  // Slow but alive: a heartbeat every 50 ms for 2.5 s is not stopped by an idle time of 1 s.
  auto slow = RunIsolated(
    [] {
      for (int n = 0; n < 50; ++n)
      {
        IsolatedHeartbeat();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    },
    1.0);
  EXPECT_TRUE(slow.Completed) << slow.Message;
  EXPECT_FALSE(slow.TimedOut);
}

TEST(DicomIO, SliceThatGdcmAbortsOnIsDropped)
{
  // Found by fuzzing: GDCM 3.0 asserts (aborts) on a file whose meta group names an unknown SOP class and
  // whose data set has a Recognition Code (0008,0010) other than ACR-NEMA's.  One such slice in a series
  // of eight costs the reader that slice (the gap is interpolated), not the process.
  const fs::path dir = Scratch("gdcmabort");
  auto           image = SmallVolume();
  WriteCTDicomSeries(image, (dir / "series").string());
  const fs::path victim = dir / "series" / "IM00004.dcm";
  std::string    bytes;
  {
    std::ifstream in(victim, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string sopClass = "1.2.840.10008.5.1.4.1.1.2";
  const auto        inMeta = bytes.find(sopClass);
  ASSERT_NE(inMeta, std::string::npos);
  bytes[inMeta] = '0';
  // The Series Time (0008,0031) becomes a Recognition Code (0008,0010), implicit or explicit VR alike.
  const std::string seriesTime{ '\x08', '\x00', '\x31', '\x00' };
  const auto        at = bytes.find(seriesTime, inMeta + sopClass.size());
  ASSERT_NE(at, std::string::npos);
  bytes[at + 2] = '\x10';
  std::ofstream(victim, std::ios::binary | std::ios::trunc) << bytes;

  // The slices are decoded by one thread, or by two at once (the child that dies then had two slices under way:
  // both are decoded again one at a time, and only the culprit is dropped).
  const unsigned int saved = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  for (const unsigned int threads : { 1u, 2u })
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
    std::ostringstream log;
    CTReadOptions      options;
    options.Log = &log;
    CTImageType::Pointer volume;
    ASSERT_NO_THROW(volume = ReadCTVolume((dir / "series").string(), options)) << log.str();
    EXPECT_NE(log.str().find("GDCM's reader aborts or hangs on (IM00004.dcm)"), std::string::npos) << log.str();
    EXPECT_EQ(log.str().find("IM00003.dcm"), std::string::npos) << log.str();
    EXPECT_EQ(log.str().find("IM00005.dcm"), std::string::npos) << log.str();
    EXPECT_EQ(volume->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
    // The other slices are the volume as written (HU are whole numbers, -500 everywhere).
    const float * v = volume->GetBufferPointer();
    for (std::size_t n = 0; n < volume->GetBufferedRegion().GetNumberOfPixels(); ++n)
    {
      ASSERT_NEAR(v[n], -500.0f, 1e-3f) << threads << " threads, voxel " << n;
    }
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(saved);
  fs::remove_all(dir);
}

TEST(ProjectionBound, MarchTakesBoundedSteps)
{
  // A ramp of 10 HU per mm along x: the iso-value 50 lies 5 mm from x = 0.
  VolumeGeometry geometry;
  geometry.Size = { { 24, 12, 12 } };
  geometry.Origin = { { -12.0, -6.0, -6.0 } };
  std::vector<float> voxels(geometry.NumberOfVoxels());
  for (std::size_t k = 0; k < 12; ++k)
    for (std::size_t j = 0; j < 12; ++j)
      for (std::size_t i = 0; i < 24; ++i)
      {
        voxels[(k * 12 + j) * 24 + i] = static_cast<float>(10.0 * (static_cast<double>(i) - 12.0));
      }
  GaussianDerivativeField              field(voxels.data(), geometry, 1.0);
  IsoSurfaceEvaluator                  evaluator(field);
  const IsoSurfaceEvaluator::PointType start = { { 0.0, 0.0, 0.0 } };
  const auto                           found = evaluator.Project(start, 50.0, 0.1, 10.0);
  ASSERT_TRUE(found.Success);
  EXPECT_NEAR(found.Point[0], 5.0, 1e-3);
  EXPECT_LE(found.Steps, 51u);
  // 5 mm in steps of 1e-12 mm would be 5e12 steps: the march stops after MaximumProjectionSteps.
  const auto tiny = evaluator.Project(start, 50.0, 1e-12, 10.0);
  EXPECT_FALSE(tiny.Success);
  // Huge, infinite and NaN search distances: no out-of-range conversion, a bounded answer.
  EXPECT_TRUE(evaluator.Project(start, 50.0, 0.1, 1e300).Success);
  EXPECT_FALSE(evaluator.Project(start, 50.0, 1e-300, std::numeric_limits<double>::infinity()).Success);
  EXPECT_FALSE(evaluator.Project(start, 50.0, 0.1, std::numeric_limits<double>::quiet_NaN()).Success);
  EXPECT_FALSE(evaluator.Project(start, 50.0, 0.1, -1.0).Success);
}

TEST(TruthJson, PolypIdMustBeAWholeNumberALongHolds)
{
  // Found by fuzzing: an id of 3.1e19 was converted to long (undefined behaviour).
  const auto truth = [](const std::string & id) {
    return ParseScanTruth(
      ParseJson("{\"polyps\": [{\"id\": " + id + ", \"centre\": [1, 2, 3], \"diameter\": 6}]}", "truth.json"),
      "truth.json");
  };
  EXPECT_EQ(truth("7").Polyps.at(0).Id, 7);
  EXPECT_EQ(truth("-3").Polyps.at(0).Id, -3);
  for (const char * bad : { "31111111111111111111", "-1e300", "2.5" })
  {
    EXPECT_THROW(truth(bad), itk::ExceptionObject) << bad;
  }
}

namespace {
std::string
Slurp(const fs::path & file)
{
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void
Put(const fs::path & file, const std::string & text)
{
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}
/** The id of a process that has just ended (reaped, so kill(pid, 0) fails with ESRCH). */
long
DeadProcessId()
{
  const pid_t child = ::fork();
  if (child == 0)
  {
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}
/** A result folder written through AtomicOutputFolder: `files` (name, text) under `options`. */
void
WriteResult(const fs::path &                                         folder,
            const std::vector<std::pair<std::string, std::string>> & files,
            const OutputFolderOptions &                              options)
{
  AtomicOutputFolder out(folder.string(), options);
  for (const auto & [name, text] : files)
  {
    Put(out.File(name), text);
  }
  out.Commit();
}
OutputFolderOptions
DetectOn(const std::string & series, bool force = false)
{
  OutputFolderOptions options;
  options.Record.Command = "detect";
  options.Record.SeriesInstanceUID = series;
  options.Force = force;
  return options;
}
} // namespace

TEST(OutputPolicy, TemporaryNamesAreExactlyTheModulesOwn)
{
  long pid = 0;
  for (const char * name : { ".out.tmp.123", ".out.tmp.123.4", ".out.tmp.123.old", ".out.tmp.123.removing" })
  {
    EXPECT_TRUE(ParseTemporaryName(name, "out", pid)) << name;
    EXPECT_EQ(pid, 123) << name;
  }
  for (const char * name : { ".out.tmp.",
                             ".out.tmp.0",
                             ".out.tmp.012",
                             ".out.tmp.12a",
                             ".out.tmp.123.bak",
                             ".out.tmp.123.",
                             ".outx.tmp.123",
                             "out.tmp.123",
                             ".out.tmp.99999999999",
                             ".x.tmp.5" })
  {
    EXPECT_FALSE(ParseTemporaryName(name, "out", pid)) << name;
  }
  EXPECT_TRUE(ProcessIsAlive(::getpid()));
  EXPECT_FALSE(ProcessIsAlive(DeadProcessId()));
  EXPECT_FALSE(ProcessIsAlive(0));
}

TEST(OutputPolicy, StaleTemporariesOfDeadProcessesGoOthersStay)
{
  const fs::path    dir = Scratch("stale");
  const std::string dead = std::to_string(DeadProcessId());
  const std::string alive = std::to_string(::getpid());
  Put(dir / (".r.tmp." + dead) / "candidates.csv", "half");
  Put(dir / (".r.tmp." + dead + ".7"), "half");
  Put(dir / (".r.tmp." + alive) / "x", "mine");
  Put(dir / (".r.tmp." + dead + ".bak"), "not ours");
  Put(dir / (".other.tmp." + dead), "another target's");
  std::ostringstream log;
  const auto         removed = RemoveStaleTemporaries((dir / "r").string(), &log, "test: ");
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(dir / (".r.tmp." + dead)));
  EXPECT_FALSE(fs::exists(dir / (".r.tmp." + dead + ".7")));
  EXPECT_TRUE(fs::exists(dir / (".r.tmp." + alive) / "x"));
  EXPECT_TRUE(fs::exists(dir / (".r.tmp." + dead + ".bak")));
  EXPECT_TRUE(fs::exists(dir / (".other.tmp." + dead)));
  const std::string notes = log.str();
  EXPECT_EQ(std::count(notes.begin(), notes.end(), '\n'), 2) << notes;
  EXPECT_NE(notes.find("test: removed "), std::string::npos) << notes;
  fs::remove_all(dir);
}

TEST(OutputPolicy, PathsAreComparedByTheirRealNames)
{
  const fs::path dir = Scratch("paths");
  fs::create_directories(dir / "in" / "series");
  Put(dir / "in" / "series" / "IM00001.dcm", "x");
  fs::create_directory_symlink(dir / "in", dir / "link");
  const std::string in = (dir / "in").string();
  EXPECT_EQ(ComparePaths(in, in + "/"), PathOverlap::Same);
  EXPECT_EQ(ComparePaths((dir / "link").string(), in), PathOverlap::Same);
  EXPECT_EQ(ComparePaths((dir / "in" / "." / "series" / "..").string(), in), PathOverlap::Same);
  EXPECT_EQ(ComparePaths((dir / "in" / "series" / "new" / "out").string(), in), PathOverlap::Inside);
  EXPECT_EQ(ComparePaths((dir / "link" / "out").string(), in), PathOverlap::Inside);
  EXPECT_EQ(ComparePaths(dir.string(), (dir / "in" / "series" / "IM00001.dcm").string()), PathOverlap::Contains);
  EXPECT_EQ(ComparePaths((dir / "in2").string(), in), PathOverlap::Apart);
  EXPECT_EQ(ComparePaths((dir / "i").string(), in), PathOverlap::Apart);
  EXPECT_EQ(CanonicalPath((dir / "link" / "series").string()), CanonicalPath(in + "/series"));
  fs::remove_all(dir);
}

TEST(OutputPolicy, ManifestRoundTripAndEntriesOutsideTheFolderAreRefused)
{
  OutputManifest m;
  m.Version = "0.1.0";
  m.Command = "detect";
  m.Arguments = { "detect", "--dicom", "d", "--out", "r" };
  m.Input = "/data/d";
  m.SeriesInstanceUID = "1.2.3";
  m.StudyInstanceUID = "1.2";
  m.Entries = { "a.csv", "images/", "images/a.png" };
  const OutputManifest back = OutputManifest::FromJson(m.ToJson(), "m.json");
  EXPECT_EQ(back.ToJson(), m.ToJson());
  EXPECT_TRUE(back.SameInputAs(m));
  OutputManifest other = m;
  other.SeriesInstanceUID = "1.2.4";
  EXPECT_FALSE(other.SameInputAs(m));
  other = m;
  other.Command = "study";
  EXPECT_FALSE(other.SameInputAs(m));
  for (const char * entry : { "../x", "/etc/passwd", "a//b", "a/./b", "a/../../b", "", "a//" })
  {
    const std::string text =
      "{\"program\": \"polyp-cad\", \"command\": \"detect\", \"entries\": [\"" + std::string(entry) + "\"]}";
    EXPECT_THROW(OutputManifest::FromJson(text, "m.json"), itk::ExceptionObject) << entry;
  }
}

TEST(OutputPolicy, ForeignFilesAreNeverReplacedOrRemoved)
{
  const fs::path dir = Scratch("foreign");
  const fs::path out = dir / "out";
  // A first result: its manifest lists what was written.
  WriteResult(out, { { "a.csv", "1" }, { "old.txt", "old" }, { "images/p.png", "png" } }, DetectOn("1.2.3"));
  const auto first = InspectOutputFolder(out.string());
  ASSERT_TRUE(first.HasManifest);
  EXPECT_EQ(first.Manifest.Entries, (std::vector<std::string>{ "a.csv", "images/", "images/p.png", "old.txt" }));
  EXPECT_TRUE(first.Foreign.empty());

  // The user adds files, one inside the program's own folder.
  Put(out / "notes.txt", "mine");
  Put(out / "reports" / "report.pdf", "%PDF");
  Put(out / "images" / "mine.png", "my png");
  const auto mixed = InspectOutputFolder(out.string());
  EXPECT_EQ(mixed.Foreign, (std::vector<std::string>{ "images/mine.png", "notes.txt", "reports/" }));
  EXPECT_THROW(AtomicOutputFolder(out.string(), DetectOn("1.2.3")), itk::ExceptionObject);

  // Forced: the program's files are replaced (old.txt, not written again, goes), the others stay as they were.
  WriteResult(out, { { "a.csv", "2" }, { "images/q.png", "q" }, { "new.txt", "new" } }, DetectOn("1.2.3", true));
  EXPECT_EQ(Slurp(out / "a.csv"), "2");
  EXPECT_EQ(Slurp(out / "new.txt"), "new");
  EXPECT_EQ(Slurp(out / "images" / "q.png"), "q");
  EXPECT_FALSE(fs::exists(out / "old.txt"));
  EXPECT_FALSE(fs::exists(out / "images" / "p.png"));
  EXPECT_EQ(Slurp(out / "notes.txt"), "mine");
  EXPECT_EQ(Slurp(out / "reports" / "report.pdf"), "%PDF");
  EXPECT_EQ(Slurp(out / "images" / "mine.png"), "my png");
  const auto second = InspectOutputFolder(out.string());
  EXPECT_TRUE(second.Manifest.Complete);
  EXPECT_EQ(second.Manifest.Entries, (std::vector<std::string>{ "a.csv", "images/", "images/q.png", "new.txt" }));

  // A foreign file where the result writes one: nothing moves, even forced.
  Put(out / "b.csv", "user's b");
  EXPECT_THROW(WriteResult(out, { { "a.csv", "3" }, { "b.csv", "3" } }, DetectOn("1.2.3", true)), itk::ExceptionObject);
  EXPECT_EQ(Slurp(out / "a.csv"), "2");
  EXPECT_EQ(Slurp(out / "b.csv"), "user's b");
  EXPECT_EQ(InspectOutputFolder(out.string()).Manifest.Entries, second.Manifest.Entries);
  for (const auto & entry : fs::directory_iterator(dir))
  {
    EXPECT_EQ(entry.path().filename(), "out") << "left beside the folder: " << entry.path();
  }
  fs::remove_all(dir);
}

TEST(OutputPolicy, AnotherSeriesResultIsReplacedOnlyWhenForced)
{
  const fs::path dir = Scratch("series");
  const fs::path out = dir / "out";
  WriteResult(out, { { "marks.json", "A" } }, DetectOn("1.2.3"));
  EXPECT_NO_THROW(CheckOutputFolder(out.string(), DetectOn("1.2.3")));
  try
  {
    CheckOutputFolder(out.string(), DetectOn("1.2.4"));
    FAIL() << "another series' result accepted";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("series 1.2.3"), std::string::npos) << e.GetDescription();
  }
  // Checked again at the commit: a result of another series committed during the run is kept.
  {
    AtomicOutputFolder late((dir / "late").string(), DetectOn("1.2.4"));
    Put(late.File("marks.json"), "B");
    WriteResult(dir / "late", { { "marks.json", "A" } }, DetectOn("1.2.3"));
    EXPECT_THROW(late.Commit(), itk::ExceptionObject);
  }
  EXPECT_EQ(Slurp(dir / "late" / "marks.json"), "A");
  WriteResult(out, { { "marks.json", "B" } }, DetectOn("1.2.4", true));
  EXPECT_EQ(Slurp(out / "marks.json"), "B");
  EXPECT_EQ(InspectOutputFolder(out.string()).Manifest.SeriesInstanceUID, "1.2.4");

  // Without a manifest (a DICOM series folder) an existing folder must be empty; forced, nothing is replaced.
  OutputFolderOptions bare;
  bare.WriteManifest = false;
  fs::create_directories(dir / "empty");
  WriteResult(dir / "empty", { { "IM00001.dcm", "slice" } }, bare);
  EXPECT_FALSE(fs::exists(dir / "empty" / OutputManifestFileName));
  EXPECT_THROW(AtomicOutputFolder((dir / "empty").string(), bare), itk::ExceptionObject);
  bare.Force = true;
  EXPECT_THROW(WriteResult(dir / "empty", { { "IM00001.dcm", "other" } }, bare), itk::ExceptionObject);
  EXPECT_EQ(Slurp(dir / "empty" / "IM00001.dcm"), "slice");
  fs::remove_all(dir);
}

TEST(OutputPolicy, SingleFileOutputs)
{
  const fs::path dir = Scratch("files");
  const fs::path file = dir / "result.csv";
  EXPECT_NO_THROW(CheckOutputFile(file.string(), false));
  Put(file, "user's");
  EXPECT_THROW(CheckOutputFile(file.string(), false), itk::ExceptionObject);
  EXPECT_NO_THROW(CheckOutputFile(file.string(), true));
  EXPECT_THROW(CheckOutputFile(dir.string(), true), itk::ExceptionObject);
  EXPECT_THROW(CheckOutputFile((dir / "no" / "x.csv").string(), true), itk::ExceptionObject);
  // A file expected to be new is not replaced when one appears during the run.
  const fs::path late = dir / "late.csv";
  ExpectNewOutputFile(late.string());
  {
    AtomicFileWriter writer(late.string());
    Put(writer.GetTemporaryPath(), "result");
    Put(late, "appeared");
    EXPECT_THROW(writer.Commit(), itk::ExceptionObject);
  }
  EXPECT_EQ(Slurp(late), "appeared");
  fs::remove(late);
  WriteTextFileAtomically(late.string(), "result");
  EXPECT_EQ(Slurp(late), "result");
  fs::remove_all(dir);
}

TEST(OutputPolicy, AFolderLeftByAKilledCommitIsStillKnown)
{
  // A commit killed while moving files leaves a manifest that lists the old and the new files, "complete":
  // false: every one of them is still the program's, and the next run replaces them.
  const fs::path dir = Scratch("killed");
  const fs::path out = dir / "out";
  OutputManifest interim;
  interim.Command = "detect";
  interim.SeriesInstanceUID = "1.2.3";
  interim.Entries = { "new.csv", "old.csv" };
  interim.Complete = false;
  Put(out / OutputManifestFileName, interim.ToJson());
  Put(out / "old.csv", "old");
  Put(out / "new.csv", "half of the new run");
  Put(out / "mine.txt", "mine");
  const auto contents = InspectOutputFolder(out.string());
  EXPECT_FALSE(contents.Manifest.Complete);
  EXPECT_EQ(contents.Foreign, std::vector<std::string>{ "mine.txt" });
  WriteResult(out, { { "new.csv", "new" } }, DetectOn("1.2.3", true));
  EXPECT_EQ(Slurp(out / "new.csv"), "new");
  EXPECT_FALSE(fs::exists(out / "old.csv"));
  EXPECT_EQ(Slurp(out / "mine.txt"), "mine");
  EXPECT_TRUE(InspectOutputFolder(out.string()).Manifest.Complete);
  fs::remove_all(dir);
}

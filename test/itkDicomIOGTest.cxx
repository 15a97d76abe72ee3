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
// DICOM in and out: the series writer's round trip, a series written by DCMTK's dump2dcm, and every
// kind of bad folder (several series, non-CT, missing / duplicate slices, non-uniform spacing, gantry
// tilt, truncated and non-DICOM files) read with a message and a decision, never a crash; each stage of
// the series reader on its own (DicomSeriesStages.*), and the reader as a pipeline source (CTVolumeReader).
#include "itkCTVolumeReader.h"
#include "itkColonPhantomImageSource.h"
#include "itkCadStructuredReport.h"
#include "itkDicomFileCheck.h"
#include "itkDicomSeriesStages.h"
#include "itkIsolatedProcess.h"
#include "itkDicomSeriesWriter.h"
#include "itkGDCMImageIO.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkMetaDataObject.h"
#include "itksys/Directory.hxx"
#include "itksys/SystemTools.hxx"

#include "gdcmAttribute.h"
#include "gdcmReader.h"
#include "gdcmWriter.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace itk::LinesOfCurvature;

namespace {
using ImageType = CTImageType;

std::string
Scratch(const std::string & name)
{
  const std::string path = std::string(LOC_TEST_OUTPUT_DIR) + "/dicom-io/" + name;
  itksys::SystemTools::RemoveADirectory(path);
  itksys::SystemTools::MakeDirectory(itksys::SystemTools::GetFilenamePath(path));
  return path;
}

/** A volume with fractional HU, an oblique orientation, odd spacing and origin. */
ImageType::Pointer
PatternVolume(unsigned nz = 12, bool rotated = true)
{
  auto                image = ImageType::New();
  ImageType::SizeType size{ { 20, 16, nz } };
  image->SetRegions(size);
  ImageType::SpacingType spacing;
  spacing[0] = 0.7;
  spacing[1] = 0.8;
  spacing[2] = 1.25;
  image->SetSpacing(spacing);
  ImageType::PointType origin;
  origin[0] = -10.5;
  origin[1] = 20.25;
  origin[2] = 30.0;
  image->SetOrigin(origin);
  ImageType::DirectionType direction;
  direction.SetIdentity();
  if (rotated)
  {
    const double             a = 0.5; // radians about z, then the slice stack tilted about x by 0.3
    const double             c = std::cos(a), s = std::sin(a), cb = std::cos(0.3), sb = std::sin(0.3);
    ImageType::DirectionType rz, rx;
    rz.SetIdentity();
    rx.SetIdentity();
    rz(0, 0) = c;
    rz(0, 1) = -s;
    rz(1, 0) = s;
    rz(1, 1) = c;
    rx(1, 1) = cb;
    rx(1, 2) = -sb;
    rx(2, 1) = sb;
    rx(2, 2) = cb;
    direction = rz * rx;
  }
  image->SetDirection(direction);
  image->Allocate();
  PortableRandom random(5);
  float *        p = image->GetBufferPointer();
  for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    p[n] = static_cast<float>(random.Uniform(-1024.0, 1500.0));
  }
  return image;
}

std::vector<std::string>
Files(const std::string & folder)
{
  itksys::Directory d;
  d.Load(folder);
  std::vector<std::string> names;
  for (unsigned long n = 0; n < d.GetNumberOfFiles(); ++n)
  {
    const std::string name = d.GetFile(n);
    if (name != "." && name != "..")
    {
      names.push_back(folder + "/" + name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

/** Replaces (or adds) a string-valued tag of a DICOM file in place. */
void
SetTag(const std::string & file, std::uint16_t group, std::uint16_t element, const std::string & value)
{
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  ASSERT_TRUE(reader.Read()) << file;
  gdcm::DataSet &   ds = reader.GetFile().GetDataSet();
  gdcm::DataElement de(gdcm::Tag(group, element));
  std::string       padded = value;
  if (padded.size() % 2)
  {
    padded += ' ';
  }
  de.SetByteValue(padded.c_str(), static_cast<std::uint32_t>(padded.size()));
  ds.Replace(de);
  gdcm::Writer writer;
  writer.SetFile(reader.GetFile());
  writer.SetFileName(file.c_str());
  ASSERT_TRUE(writer.Write()) << file;
}

std::string
Position(const ImageType * image, double k, double shiftRow = 0.0)
{
  ImageType::PointType p;
  for (unsigned r = 0; r < 3; ++r)
  {
    p[r] = image->GetOrigin()[r] + image->GetDirection()(r, 2) * k * image->GetSpacing()[2] +
           image->GetDirection()(r, 0) * shiftRow;
  }
  char buffer[128];
  std::snprintf(buffer, sizeof(buffer), "%.6f\\%.6f\\%.6f", p[0], p[1], p[2]);
  return buffer;
}

float
Voxel(const ImageType * image, long i, long j, long k)
{
  ImageType::IndexType index{ { i, j, k } };
  return image->GetPixel(index);
}

/** Every voxel of slice k of `a` against slice kb of `b`: largest difference. */
double
SliceDifference(const ImageType * a, long k, const ImageType * b, long kb)
{
  double     worst = 0.0;
  const auto size = a->GetLargestPossibleRegion().GetSize();
  for (long j = 0; j < static_cast<long>(size[1]); ++j)
  {
    for (long i = 0; i < static_cast<long>(size[0]); ++i)
    {
      worst = std::max(worst, std::abs(static_cast<double>(Voxel(a, i, j, k)) - Voxel(b, i, j, kb)));
    }
  }
  return worst;
}

ImageType::Pointer
Read(const std::string & folder, std::string * log, const std::string & series = "")
{
  std::ostringstream out;
  CTReadOptions      options;
  options.Log = &out;
  options.SeriesUID = series;
  auto image = ReadCTVolume(folder, options);
  *log = out.str();
  return image;
}

std::string
ReadError(const std::string & folder, const std::string & series = "")
{
  try
  {
    std::string log;
    Read(folder, &log, series);
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string what = e.GetDescription();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << folder << ": read without an error";
  return {};
}

bool
Contains(const std::string & text, const std::string & words)
{
  return text.find(words) != std::string::npos;
}

/** A series of the pattern volume (rounded HU), written to `folder`; returns the rounded volume. */
ImageType::Pointer
WritePattern(const std::string & folder, DicomSeriesOptions options = {}, unsigned nz = 12, bool rotated = false)
{
  auto image = PatternVolume(nz, rotated);
  WriteCTDicomSeries(image, folder, options);
  for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    image->GetBufferPointer()[n] = std::round(image->GetBufferPointer()[n]);
  }
  return image;
}
} // namespace

TEST(DicomIO, RoundTripKeepsVoxelsSpacingOriginAndDirection)
{
  const std::string folder = Scratch("roundtrip");
  auto              image = PatternVolume(12, true);
  const std::string series = WriteCTDicomSeries(image, folder);
  ASSERT_EQ(Files(folder).size(), 12u);
  std::string log;
  auto        back = Read(folder, &log);
  EXPECT_TRUE(log.empty()) << log;
  ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
  for (unsigned d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(back->GetSpacing()[d], image->GetSpacing()[d], 1e-4);
    EXPECT_NEAR(back->GetOrigin()[d], image->GetOrigin()[d], 1e-4);
    for (unsigned e = 0; e < 3; ++e)
    {
      EXPECT_NEAR(back->GetDirection()(d, e), image->GetDirection()(d, e), 1e-5);
    }
  }
  double worst = 0.0;
  for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    worst = std::max(worst, std::abs(static_cast<double>(back->GetBufferPointer()[n]) - image->GetBufferPointer()[n]));
  }
  EXPECT_LE(worst, 0.5 + 1e-4); // rounding to whole HU, the rescale's resolution
  std::string carried;
  EXPECT_TRUE(itk::ExposeMetaData<std::string>(back->GetMetaDataDictionary(), "0020|000e", carried));
  EXPECT_NE(carried.find(series), std::string::npos); // the first slice's attributes travel with the volume

  // The tags a viewer and a PACS need.
  auto io = itk::GDCMImageIO::New();
  io->SetFileName(Files(folder)[3]);
  io->ReadImageInformation();
  const auto & dict = io->GetMetaDataDictionary();
  auto         tag = [&](const char * key) {
    std::string value;
    itk::ExposeMetaData<std::string>(dict, key, value);
    while (!value.empty() && (value.back() == ' ' || value.back() == '\0'))
    {
      value.pop_back();
    }
    return value;
  };
  EXPECT_EQ(tag("0008|0060"), "CT");
  EXPECT_EQ(tag("0008|0016"), "1.2.840.10008.5.1.4.1.1.2");
  EXPECT_EQ(tag("0020|000e"), series);
  EXPECT_FALSE(tag("0020|000d").empty());
  EXPECT_FALSE(tag("0010|0020").empty());
  EXPECT_FALSE(tag("0008|0018").empty());
  EXPECT_EQ(tag("0020|0013"), "4");
  EXPECT_EQ(tag("0028|1052"), "-1024");
  EXPECT_EQ(tag("0028|1053"), "1");
  EXPECT_NEAR(std::atof(tag("0018|0050").c_str()), 1.25, 1e-6);
  EXPECT_FALSE(tag("0020|0037").empty());
  EXPECT_FALSE(tag("0028|0030").empty());
  auto io2 = itk::GDCMImageIO::New();
  io2->SetFileName(Files(folder)[4]);
  io2->ReadImageInformation();
  std::string sop2;
  itk::ExposeMetaData<std::string>(io2->GetMetaDataDictionary(), "0008|0018", sop2);
  EXPECT_NE(sop2, tag("0008|0018"));

  // Writing again into the folder is refused (a series folder carries no manifest, so nothing in it is ever
  // replaced): the series stays as it was, and no temporary is left behind.
  const auto before = Files(folder);
  EXPECT_THROW(WriteCTDicomSeries(image, folder), itk::ExceptionObject);
  EXPECT_EQ(Files(folder), before);
  for (const auto & f : Files(itksys::SystemTools::GetFilenamePath(folder)))
  {
    EXPECT_FALSE(Contains(f, ".tmp.")) << f;
  }
}

TEST(DicomIO, PhantomRoundTrip)
{
  auto                                              source = itk::ColonPhantomImageSource<ImageType>::New();
  itk::ColonPhantomImageSource<ImageType>::SizeType size{ { 184, 184, 150 } };
  source->SetSize(size);
  source->SetNumberOfPolyps(3);
  source->Update();
  const std::string folder = Scratch("phantom");
  WriteCTDicomSeries(source->GetOutput(), folder);
  std::string  log;
  auto         back = Read(folder, &log);
  const auto * image = source->GetOutput();
  ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
  double worst = 0.0;
  for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    worst = std::max(worst, std::abs(static_cast<double>(back->GetBufferPointer()[n]) - image->GetBufferPointer()[n]));
  }
  EXPECT_LE(worst, 0.5 + 1e-4);
  for (unsigned d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(back->GetOrigin()[d], image->GetOrigin()[d], 1e-4);
    EXPECT_NEAR(back->GetSpacing()[d], image->GetSpacing()[d], 1e-4);
  }
}

TEST(DicomIO, ReadsASeriesWrittenByDcmtk)
{
  // Five sagittal slices written by DCMTK's dump2dcm, files in reverse order of position, slope 2,
  // intercept -1000: HU = 2 * stored - 1000.
  const std::string folder = Scratch("dcmtk");
  itksys::SystemTools::MakeDirectory(folder);
  const unsigned rows = 3, columns = 4;
  auto           stored = [](unsigned i, unsigned j, unsigned k) { return 100 + 10 * i + 50 * j + 200 * k; };
  for (unsigned k = 0; k < 5; ++k)
  {
    std::ostringstream dump;
    dump << "(0008,0016) UI =CTImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7777.1." << k + 1
         << "]\n(0008,0060) CS [CT]\n(0010,0010) PN [DCMTK^TEST]\n(0010,0020) LO [T1]\n"
         << "(0020,000d) UI [1.2.826.0.1.3680043.9.7777.2]\n(0020,000e) UI [1.2.826.0.1.3680043.9.7777.3]\n"
         << "(0020,0013) IS [" << 5 - k << "]\n"
         << "(0020,0032) DS [" << 12.5 + 2.0 * k << "\\-30\\40]\n(0020,0037) DS [0\\1\\0\\0\\0\\-1]\n"
         << "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0010) US " << rows << "\n(0028,0011) US " << columns
         << "\n(0028,0030) DS [0.9\\0.6]\n(0018,0050) DS [2.0]\n"
         << "(0028,0100) US 16\n(0028,0101) US 16\n(0028,0102) US 15\n(0028,0103) US 0\n"
         << "(0028,1052) DS [-1000]\n(0028,1053) DS [2]\n(7fe0,0010) OW ";
    for (unsigned j = 0; j < rows; ++j)
    {
      for (unsigned i = 0; i < columns; ++i)
      {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "%04x", stored(i, j, k));
        dump << (i + j ? "\\" : "") << hex;
      }
    }
    dump << "\n";
    const std::string dumpFile = folder + "/slice.dump";
    std::ofstream(dumpFile) << dump.str();
    char name[32];
    std::snprintf(name, sizeof(name), "/file%02u.dcm", 9 - k);
    const std::string command = std::string(LOC_DUMP2DCM) + " +te " + dumpFile + " " + folder + name;
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::remove(dumpFile.c_str());
  }
  std::string log;
  auto        image = Read(folder, &log);
  EXPECT_TRUE(log.empty()) << log;
  const auto size = image->GetLargestPossibleRegion().GetSize();
  ASSERT_EQ(size[0], columns);
  ASSERT_EQ(size[1], rows);
  ASSERT_EQ(size[2], 5u);
  EXPECT_NEAR(image->GetSpacing()[0], 0.6, 1e-6); // PixelSpacing is row spacing \ column spacing
  EXPECT_NEAR(image->GetSpacing()[1], 0.9, 1e-6);
  EXPECT_NEAR(image->GetSpacing()[2], 2.0, 1e-6); // from the positions
  // Rows along +y, columns along -z: the normal is (1, 0, 0) x ... = row x column = (-1, 0, 0)?  No:
  // (0,1,0) x (0,0,-1) = (-1, 0, 0), so the first slice is the one with the largest x.
  EXPECT_NEAR(image->GetDirection()(0, 2), -1.0, 1e-9);
  EXPECT_NEAR(image->GetDirection()(1, 0), 1.0, 1e-9);
  EXPECT_NEAR(image->GetDirection()(2, 1), -1.0, 1e-9);
  EXPECT_NEAR(image->GetOrigin()[0], 12.5 + 8.0, 1e-6);
  EXPECT_NEAR(image->GetOrigin()[1], -30.0, 1e-6);
  EXPECT_NEAR(image->GetOrigin()[2], 40.0, 1e-6);
  for (unsigned k = 0; k < 5; ++k)
  {
    for (unsigned j = 0; j < rows; ++j)
    {
      for (unsigned i = 0; i < columns; ++i)
      {
        EXPECT_NEAR(Voxel(image, i, j, k), 2.0 * stored(i, j, 4 - k) - 1000.0, 1e-3);
      }
    }
  }
}

TEST(DicomIO, SeveralSeriesPicksTheCTSeriesWithMostSlicesOrTheNamedOne)
{
  const std::string  folder = Scratch("several");
  DicomSeriesOptions a, b;
  a.SeriesInstanceUID = "1.2.826.0.1.3680043.9.7777.10";
  b.SeriesInstanceUID = "1.2.826.0.1.3680043.9.7777.11";
  b.StudyInstanceUID = a.StudyInstanceUID = "1.2.826.0.1.3680043.9.7777.12";
  auto large = WritePattern(folder + "/a", a, 12);
  auto small = WritePattern(folder + "/b", b, 6);
  itksys::SystemTools::MakeDirectory(folder + "/mixed");
  for (const auto * sub : { "/a", "/b" })
  {
    for (const auto & f : Files(folder + sub))
    {
      itksys::SystemTools::CopyFileAlways(f, folder + "/mixed/" + (sub + 1) + itksys::SystemTools::GetFilenameName(f));
    }
  }
  std::string log;
  auto        image = Read(folder + "/mixed", &log);
  EXPECT_EQ(image->GetLargestPossibleRegion().GetSize(2), 12u);
  EXPECT_TRUE(Contains(log, "2 series")) << log;
  EXPECT_TRUE(Contains(log, b.SeriesInstanceUID)) << log;
  EXPECT_LE(SliceDifference(image, 3, large, 3), 1e-3);

  auto named = Read(folder + "/mixed", &log, b.SeriesInstanceUID);
  EXPECT_EQ(named->GetLargestPossibleRegion().GetSize(2), 6u);
  EXPECT_LE(SliceDifference(named, 2, small, 2), 1e-3);

  const std::string error = ReadError(folder + "/mixed", "1.2.3.999");
  EXPECT_TRUE(Contains(error, "no series 1.2.3.999")) << error;
  EXPECT_TRUE(Contains(error, a.SeriesInstanceUID)) << error;
}

TEST(DicomIO, NonCTSeriesAreSkippedUnlessNamed)
{
  const std::string  folder = Scratch("nonct");
  DicomSeriesOptions mr, ct;
  mr.Modality = "MR";
  mr.SeriesInstanceUID = "1.2.826.0.1.3680043.9.7777.20";
  ct.SeriesInstanceUID = "1.2.826.0.1.3680043.9.7777.21";
  WritePattern(folder + "/mr", mr, 12);
  WritePattern(folder + "/ct", ct, 6);
  itksys::SystemTools::MakeDirectory(folder + "/mixed");
  for (const auto * sub : { "/mr", "/ct" })
  {
    for (const auto & f : Files(folder + sub))
    {
      itksys::SystemTools::CopyFileAlways(f, folder + "/mixed/" + (sub + 1) + itksys::SystemTools::GetFilenameName(f));
    }
  }
  std::string log;
  auto        image = Read(folder + "/mixed", &log);
  EXPECT_EQ(image->GetLargestPossibleRegion().GetSize(2), 6u);
  EXPECT_TRUE(Contains(log, "not CT")) << log;

  const std::string error = ReadError(folder + "/mr");
  EXPECT_TRUE(Contains(error, "no CT series")) << error;
  EXPECT_TRUE(Contains(error, "MR")) << error;
  auto forced = Read(folder + "/mr", &log, mr.SeriesInstanceUID);
  EXPECT_EQ(forced->GetLargestPossibleRegion().GetSize(2), 12u);
  EXPECT_TRUE(Contains(log, "not CT")) << log;
}

TEST(DicomIO, MissingSliceIsInterpolated)
{
  const std::string folder = Scratch("missing");
  auto              original = WritePattern(folder);
  std::remove(Files(folder)[5].c_str());
  std::string log;
  auto        image = Read(folder, &log);
  ASSERT_EQ(image->GetLargestPossibleRegion().GetSize(2), 12u);
  EXPECT_TRUE(Contains(log, "1 slice(s) missing")) << log;
  EXPECT_NEAR(image->GetSpacing()[2], 1.25, 1e-6);
  EXPECT_LE(SliceDifference(image, 4, original, 4), 1e-3);
  EXPECT_LE(SliceDifference(image, 6, original, 6), 1e-3);
  double worst = 0.0;
  for (long j = 0; j < 16; ++j)
  {
    for (long i = 0; i < 20; ++i)
    {
      worst =
        std::max(worst, std::abs(Voxel(image, i, j, 5) - 0.5 * (Voxel(original, i, j, 4) + Voxel(original, i, j, 6))));
    }
  }
  EXPECT_LE(worst, 1e-2);
}

TEST(DicomIO, DuplicateSliceIsDropped)
{
  const std::string folder = Scratch("duplicate");
  auto              original = WritePattern(folder);
  itksys::SystemTools::CopyFileAlways(Files(folder)[3], folder + "/ZZcopy.dcm");
  std::string log;
  auto        image = Read(folder, &log);
  ASSERT_EQ(image->GetLargestPossibleRegion().GetSize(2), 12u);
  EXPECT_TRUE(Contains(log, "1 duplicate")) << log;
  for (long k = 0; k < 12; ++k)
  {
    EXPECT_LE(SliceDifference(image, k, original, k), 1e-3) << k;
  }
}

TEST(DicomIO, NonUniformSpacingIsResampled)
{
  const std::string folder = Scratch("nonuniform");
  auto              original = WritePattern(folder);
  const auto        files = Files(folder);
  for (unsigned k = 8; k < 12; ++k)
  {
    SetTag(files[k], 0x0020, 0x0032, Position(original, k + 0.5)); // a step of 1.875 mm between 7 and 8
  }
  std::string log;
  auto        image = Read(folder, &log);
  EXPECT_TRUE(Contains(log, "spacing varies")) << log;
  EXPECT_NEAR(image->GetSpacing()[2], 1.25, 1e-6);
  ASSERT_EQ(image->GetLargestPossibleRegion().GetSize(2), 12u); // span 11.5 steps, rounded
  EXPECT_LE(SliceDifference(image, 7, original, 7), 1e-3);
  // Output slice 9 lies half-way between input slices 8 (at 8.5) and 9 (at 9.5).
  double worst = 0.0;
  for (long j = 0; j < 16; ++j)
  {
    for (long i = 0; i < 20; ++i)
    {
      worst =
        std::max(worst, std::abs(Voxel(image, i, j, 9) - 0.5 * (Voxel(original, i, j, 8) + Voxel(original, i, j, 9))));
    }
  }
  EXPECT_LE(worst, 1e-2);
}

TEST(DicomIO, GantryTiltIsCorrected)
{
  const std::string folder = Scratch("tilt");
  auto              original = WritePattern(folder);
  const auto        files = Files(folder);
  // Each slice moved one pixel further along the rows: a tilted stack.
  for (unsigned k = 0; k < 12; ++k)
  {
    SetTag(files[k], 0x0020, 0x0032, Position(original, k, k * original->GetSpacing()[0]));
    SetTag(files[k], 0x0018, 0x1120, "29.25");
  }
  std::string log;
  auto        image = Read(folder, &log);
  EXPECT_TRUE(Contains(log, "gantry tilt")) << log;
  EXPECT_TRUE(Contains(log, "resampled")) << log;
  ASSERT_EQ(image->GetLargestPossibleRegion().GetSize(2), 12u);
  for (long k = 0; k < 12; ++k)
  {
    for (long i = 0; i < 20; ++i)
    {
      const double expected = i >= k ? Voxel(original, i - k, 7, k) : -1024.0;
      EXPECT_NEAR(Voxel(image, i, 7, k), expected, 1e-2) << i << " " << k;
    }
  }
}

TEST(DicomIO, TruncatedAndForeignFilesAreReported)
{
  const std::string folder = Scratch("truncated");
  auto              original = WritePattern(folder);
  const auto        files = Files(folder);
  {
    std::ifstream in(files[6], std::ios::binary);
    std::string   bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(files[6], std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 6 / 10));
  }
  std::ofstream(folder + "/readme.txt") << "not an image\n";
  std::string log;
  auto        image = Read(folder, &log);
  ASSERT_EQ(image->GetLargestPossibleRegion().GetSize(2), 12u);
  EXPECT_TRUE(Contains(log, "not DICOM (readme.txt)")) << log;
  EXPECT_TRUE(Contains(log, "damaged DICOM file(s) that cannot be parsed (truncated?: IM00007.dcm)")) << log;
  EXPECT_TRUE(Contains(log, "missing")) << log;
  EXPECT_LE(SliceDifference(image, 5, original, 5), 1e-3);
}

TEST(DicomIO, UnusableFoldersGiveOneLineErrors)
{
  const std::string empty = Scratch("empty");
  itksys::SystemTools::MakeDirectory(empty);
  EXPECT_TRUE(Contains(ReadError(empty), "no files"));

  const std::string foreign = Scratch("foreign");
  itksys::SystemTools::MakeDirectory(foreign);
  std::ofstream(foreign + "/a.txt") << "hello\n";
  std::ofstream(foreign + "/b.bin") << std::string(2000, '\x01');
  EXPECT_TRUE(Contains(ReadError(foreign), "no DICOM files"));

  const std::string single = Scratch("single");
  WritePattern(single, {}, 1);
  EXPECT_TRUE(Contains(ReadError(single), "at least 2"));

  EXPECT_TRUE(Contains(ReadError(Scratch("does-not-exist")), "no such file"));
}

TEST(DicomIO, MultiFrameFileIsReadAsAVolume)
{
  const std::string folder = Scratch("multiframe");
  itksys::SystemTools::MakeDirectory(folder);
  auto image = PatternVolume(6, false);
  for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    image->GetBufferPointer()[n] = std::round(image->GetBufferPointer()[n]);
  }
  using ShortImage = itk::Image<short, 3>;
  auto stored = ShortImage::New();
  stored->CopyInformation(image);
  stored->SetRegions(image->GetLargestPossibleRegion());
  stored->Allocate();
  for (std::size_t n = 0; n < image->GetBufferedRegion().GetNumberOfPixels(); ++n)
  {
    stored->GetBufferPointer()[n] = static_cast<short>(image->GetBufferPointer()[n]);
  }
  itk::EncapsulateMetaData<std::string>(stored->GetMetaDataDictionary(), "0008|0060", "CT");
  itk::EncapsulateMetaData<std::string>(stored->GetMetaDataDictionary(), "0028|0004", "MONOCHROME2");
  auto writer = itk::ImageFileWriter<ShortImage>::New();
  writer->SetInput(stored);
  writer->SetImageIO(itk::GDCMImageIO::New());
  writer->SetFileName(folder + "/volume.dcm");
  writer->Update();
  std::string log;
  auto        back = Read(folder, &log);
  EXPECT_TRUE(Contains(log, "multi-frame")) << log;
  ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(2), 6u);
  for (long k = 0; k < 6; ++k)
  {
    EXPECT_LE(SliceDifference(back, k, image, k), 1e-3) << k;
  }
}

TEST(DicomIO, SliceReferencesListTheInstancesInSliceOrder)
{
  const std::string folder = Scratch("slice-references");
  WritePattern(folder, {}, 12, true);
  std::string log;
  const auto  back = Read(folder, &log);
  const auto  references = VolumeSliceReferences(back->GetMetaDataDictionary());
  const auto  files = Files(folder); // IM00001.dcm ... in the volume's slice order
  ASSERT_EQ(references.size(), files.size());
  for (std::size_t k = 0; k < files.size(); ++k)
  {
    auto io = itk::GDCMImageIO::New();
    io->SetFileName(files[k]);
    io->ReadImageInformation();
    std::string uid;
    itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), "0008|0018", uid);
    while (!uid.empty() && (uid.back() == ' ' || uid.back() == '\0'))
    {
      uid.pop_back();
    }
    EXPECT_EQ(references[k].SOPInstanceUID, uid) << k;
    EXPECT_EQ(references[k].SOPClassUID, "1.2.840.10008.5.1.4.1.1.2") << k;
  }
  // A volume that did not come from DICOM has none.
  EXPECT_TRUE(VolumeSliceReferences(PatternVolume(4)->GetMetaDataDictionary()).empty());
}

TEST(CadStructuredReport, PointsScoresAndReferencesComeBackFromBothReports)
{
  const std::string  folder = Scratch("sr-series");
  DicomSeriesOptions options;
  options.PatientPosition = "FFP";
  WritePattern(folder, options, 12, true);
  std::string                   log;
  const auto                    image = Read(folder, &log);
  std::vector<CadReportFinding> findings(3);
  findings[0] = { 7, { { -12.3456, 40.5, 33.125 } }, 8.25, 0.9 };
  findings[1] = { 3, { { 250.75, -199.5, 1.0 } }, 12.5, 0.5 };
  findings[2] = { 11, { { 0.001, -0.002, 300.0 } }, 5.04, 0.123456 };
  const std::string out = Scratch("sr-out");
  itksys::SystemTools::MakeDirectory(out);
  const auto  files = WriteCadStructuredReports(image, findings, out + "/colon.dcm", out + "/tid1500.dcm");
  std::string frame;
  itk::ExposeMetaData<std::string>(image->GetMetaDataDictionary(), "0020|0052", frame);
  while (!frame.empty() && (frame.back() == ' ' || frame.back() == '\0'))
  {
    frame.pop_back();
  }
  const auto references = VolumeSliceReferences(image->GetMetaDataDictionary());
  const auto colon = ReadCadStructuredReport(files.ColonCadFile);
  const auto tid1500 = ReadCadStructuredReport(files.MeasurementReportFile);
  EXPECT_EQ(colon.SOPClassUID, "1.2.840.10008.5.1.4.1.1.88.69");
  EXPECT_EQ(colon.TemplateIdentifier, "4120");
  EXPECT_EQ(colon.SOPInstanceUID, files.ColonCadSOPInstanceUID);
  EXPECT_EQ(tid1500.SOPClassUID, "1.2.840.10008.5.1.4.1.1.88.34");
  EXPECT_EQ(tid1500.TemplateIdentifier, "1500");
  EXPECT_EQ(tid1500.SOPInstanceUID, files.MeasurementReportSOPInstanceUID);
  EXPECT_EQ(tid1500.ImageReferences.size(), references.size());
  for (const auto * report : { &colon, &tid1500 })
  {
    EXPECT_EQ(report->FrameOfReferenceUID, frame);
    EXPECT_EQ(report->EvidenceInstances.size(), references.size());
    EXPECT_EQ(report->Manufacturer, "LinesOfCurvature");
    ASSERT_EQ(report->Findings.size(), findings.size());
    for (std::size_t n = 0; n < findings.size(); ++n)
    {
      const auto & f = report->Findings[n];
      EXPECT_TRUE(f.HasPoint);
      EXPECT_EQ(f.FrameOfReferenceUID, frame);
      EXPECT_EQ(f.FindingCode, "68496003");
      for (unsigned a = 0; a < 3; ++a)
      {
        EXPECT_NEAR(f.Point[a], findings[n].Position[a], 1e-4) << n; // SCOORD3D holds 32-bit floats
      }
      EXPECT_NEAR(f.CertaintyPercent, 100.0 * findings[n].Score, 1e-4) << n;
      EXPECT_NEAR(f.DiameterMm, std::round(findings[n].DiameterMm * 100.0) / 100.0, 1e-9) << n;
      EXPECT_EQ(f.TrackingUID, colon.Findings[n].TrackingUID); // the same mark in both reports
      EXPECT_EQ(f.TrackingIdentifier, "polyp-cad mark " + std::to_string(n + 1));
    }
  }
  // No marks: reports without findings.
  const auto none = WriteCadStructuredReports(image, {}, out + "/colon0.dcm", out + "/tid0.dcm");
  EXPECT_TRUE(ReadCadStructuredReport(none.ColonCadFile).Findings.empty());
  EXPECT_TRUE(ReadCadStructuredReport(none.MeasurementReportFile).Findings.empty());

  // Refused, with nothing written: a score that is not a probability, a series without frame of reference or not
  // CT, a volume that is not a DICOM series; a file that is not a report.
  auto bad = findings;
  bad[1].Score = 1.5;
  EXPECT_THROW(WriteCadStructuredReports(image, bad, out + "/bad1.dcm", out + "/bad2.dcm"), itk::ExceptionObject);
  EXPECT_FALSE(itksys::SystemTools::FileExists(out + "/bad1.dcm"));
  auto copy = ImageType::New();
  copy->Graft(image);
  itk::MetaDataDictionary dictionary = image->GetMetaDataDictionary();
  dictionary.Erase("0020|0052");
  copy->SetMetaDataDictionary(dictionary);
  try
  {
    CheckCadReportSource(copy, "series");
    ADD_FAILURE() << "a series without frame of reference was accepted";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_TRUE(Contains(e.GetDescription(), "no Frame of Reference UID")) << e.GetDescription();
  }
  dictionary = image->GetMetaDataDictionary();
  itk::EncapsulateMetaData<std::string>(dictionary, "0008|0060", "MR");
  copy->SetMetaDataDictionary(dictionary);
  EXPECT_THROW(CheckCadReportSource(copy, "series"), itk::ExceptionObject);
  EXPECT_THROW(CheckCadReportSource(PatternVolume(4), "volume"), itk::ExceptionObject);
  EXPECT_THROW(ReadCadStructuredReport(Files(folder)[0]), itk::ExceptionObject);
  EXPECT_THROW(ReadCadStructuredReport(out + "/absent.dcm"), itk::ExceptionObject);
}

// ---- The series reader's stages, one test each (itkDicomSeriesStages.h) ----

namespace {
namespace DS = itk::LinesOfCurvature::DicomSeries;

/** A header of `file` in series `uid`: a 4 x 3 slice at `position` (x\\y\\z text) with identity orientation. */
DS::DicomFileHeader
Header(const std::string & file,
       const std::string & uid,
       const std::string & modality = "CT",
       const std::string & position = "0\\0\\0",
       const std::string & orientation = "1\\0\\0\\0\\1\\0")
{
  DS::DicomFileHeader h;
  h.File = file;
  h.SeriesInstanceUID = uid;
  h.Modality = modality;
  h.ImagePositionPatient = position;
  h.ImageOrientationPatient = orientation;
  h.Rows = "3";
  h.Columns = "4";
  h.PixelSpacing = "1\\1";
  h.SOPInstanceUID = file + ".uid";
  return h;
}

/** A decoded 4 x 3 slice of constant `value` at `along` mm on the z axis, its position shifted by `u` mm along x. */
DS::DicomSlice
Slice(const std::string & name, double along, float value, double u = 0.0)
{
  DS::DicomSlice s;
  s.Name = name;
  s.Position = { u, 0.0, along };
  s.Orientation = { 1, 0, 0, 0, 1, 0 };
  s.Rows = 3;
  s.Columns = 4;
  s.Along = along;
  s.SOPInstanceUID = name + ".uid";
  s.Pixels = itk::Image<float, 2>::New();
  s.Pixels->SetRegions(itk::Image<float, 2>::SizeType{ { 4, 3 } });
  s.Pixels->Allocate();
  s.Pixels->FillBuffer(value);
  return s;
}

DS::DicomSliceStack
Stack(std::vector<DS::DicomSlice> slices)
{
  DS::DicomSliceStack stack;
  stack.SeriesInstanceUID = "1.2.3";
  stack.Slices = std::move(slices);
  stack.Row = { 1, 0, 0 };
  stack.Column = { 0, 1, 0 };
  stack.Normal = { 0, 0, 1 };
  return stack;
}

bool
AnyContains(const std::vector<std::string> & notes, const std::string & words)
{
  return std::any_of(notes.begin(), notes.end(), [&](const std::string & n) { return Contains(n, words); });
}
} // namespace

TEST(DicomSeriesStages, ListFindsFilesAtTheTopOrInSubFolders)
{
  const std::string top = Scratch("stage-list");
  itksys::SystemTools::MakeDirectory(top);
  std::ofstream(top + "/b.dcm") << "b";
  std::ofstream(top + "/a.dcm") << "a";
  std::ofstream(top + "/DICOMDIR") << "index";
  std::vector<std::string> notes;
  EXPECT_EQ(DS::ListFiles(top, notes), (std::vector<std::string>{ top + "/a.dcm", top + "/b.dcm" }));
  EXPECT_TRUE(notes.empty());

  // A CD layout: DICOMDIR beside nested folders; hidden entries inside them are not searched.
  const std::string cd = Scratch("stage-list-cd");
  itksys::SystemTools::MakeDirectory(cd + "/DICOM/ST1/SE1");
  itksys::SystemTools::MakeDirectory(cd + "/DICOM/.hidden");
  std::ofstream(cd + "/DICOMDIR") << "index";
  std::ofstream(cd + "/DICOM/ST1/SE1/IM1") << "1";
  std::ofstream(cd + "/DICOM/ST1/SE1/IM2") << "2";
  std::ofstream(cd + "/DICOM/.hidden/IM3") << "3";
  notes.clear();
  const auto files = DS::ListFiles(cd, notes);
  EXPECT_EQ(files, (std::vector<std::string>{ cd + "/DICOM/ST1/SE1/IM1", cd + "/DICOM/ST1/SE1/IM2" }));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_TRUE(Contains(notes[0], "a DICOMDIR and no files at the top")) << notes[0];

  const std::string empty = Scratch("stage-list-empty");
  itksys::SystemTools::MakeDirectory(empty);
  EXPECT_THROW(DS::ListFiles(empty, notes), itk::ExceptionObject);
}

namespace {
/** A six-slice series with its third file cut in half and a text file beside it; returns the folder's files. */
std::vector<std::string>
SeriesWithADamagedAndAForeignFile(const std::string & folder)
{
  WritePattern(folder, {}, 6);
  auto files = Files(folder);
  {
    std::ifstream in(files[2], std::ios::binary);
    std::string   bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(files[2], std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2)); // its pixel data no longer fits
  }
  std::ofstream(folder + "/notes.txt") << "not an image\n";
  return Files(folder);
}
} // namespace

TEST(DicomSeriesStages, ScreenKeepsWhatGdcmMayParse)
{
  const std::string folder = Scratch("stage-screen");
  const auto        files = SeriesWithADamagedAndAForeignFile(folder);
  const auto        screened = DS::ScreenFiles(files);
  EXPECT_EQ(std::count(screened.begin(), screened.end(), files[2]), 0) << "the truncated file is screened out";
  EXPECT_EQ(std::count(screened.begin(), screened.end(), folder + "/notes.txt"), 0);
  EXPECT_EQ(screened.size(), 5u);
  EXPECT_TRUE(std::is_sorted(screened.begin(), screened.end()));
}

TEST(DicomSeriesStages, ScanReadsTheHeadersAndReportsTheOtherFiles)
{
  const std::string        folder = Scratch("stage-scan");
  const auto               files = SeriesWithADamagedAndAForeignFile(folder);
  std::vector<std::string> notes;
  const auto               headers = DS::ScanHeaders(folder, files, DS::ScreenFiles(files), notes);
  ASSERT_EQ(headers.size(), 5u);
  EXPECT_TRUE(AnyContains(notes, "not DICOM (notes.txt)"));
  EXPECT_TRUE(AnyContains(notes, "damaged DICOM file(s) that cannot be parsed"));
  for (const auto & h : headers)
  {
    ASSERT_TRUE(h.Modality && h.Rows && h.Columns && h.PixelSpacing && h.ImagePositionPatient) << h.File;
    EXPECT_EQ(TrimDicomValue(*h.Modality), "CT");
    EXPECT_EQ(std::atoi(h.Rows->c_str()), 16);
    EXPECT_EQ(std::atoi(h.Columns->c_str()), 20);
    EXPECT_FALSE(h.NumberOfFrames.has_value() && std::atoi(h.NumberOfFrames->c_str()) > 1);
  }
  EXPECT_THROW(DS::ScanHeaders(folder, { folder + "/notes.txt" }, {}, notes), itk::ExceptionObject);
}

TEST(DicomSeriesStages, PickSeriesTakesTheLargestCTSeriesOrTheNamedOne)
{
  std::vector<DS::DicomFileHeader> headers;
  for (int n = 0; n < 3; ++n)
  {
    headers.push_back(Header("a" + std::to_string(n), "1.1"));
  }
  for (int n = 0; n < 5; ++n)
  {
    headers.push_back(Header("b" + std::to_string(n), "1.2"));
  }
  headers.back().SamplesPerPixel = "3"; // a colour file among them
  for (int n = 0; n < 7; ++n)
  {
    headers.push_back(Header("c" + std::to_string(n), "1.3", "MR"));
  }
  std::vector<std::string> notes;
  const auto               largest = DS::PickSeries("f", headers, "", notes);
  EXPECT_EQ(largest.SeriesInstanceUID, "1.2");
  EXPECT_EQ(largest.Files.size(), 4u) << "the colour file is dropped";
  EXPECT_TRUE(AnyContains(notes, "3 series; reading 1.2"));
  EXPECT_TRUE(AnyContains(notes, "1.3 (MR, 7 file(s)) [not CT]"));
  EXPECT_TRUE(AnyContains(notes, "other than one sample per pixel (b4)"));

  notes.clear();
  const auto named = DS::PickSeries("f", headers, "1.3", notes);
  EXPECT_EQ(named.Files.size(), 7u);
  EXPECT_TRUE(AnyContains(notes, "is not CT; reading it as asked"));
  EXPECT_THROW(DS::PickSeries("f", headers, "9.9", notes), itk::ExceptionObject);
  const std::vector<DS::DicomFileHeader> mrOnly(headers.end() - 7, headers.end());
  EXPECT_THROW(DS::PickSeries("f", mrOnly, "", notes), itk::ExceptionObject);

  DS::DicomSeriesChoice single{ "1.4", { Header("m", "1.4") } };
  EXPECT_EQ(DS::MultiFrameCount(single), 0);
  single.Files[0].NumberOfFrames = "40";
  EXPECT_EQ(DS::MultiFrameCount(single), 40);
  single.Files.push_back(Header("n", "1.4"));
  EXPECT_EQ(DS::MultiFrameCount(single), 0) << "two files are not one multi-frame volume";
}

TEST(DicomSeriesStages, MajorityGeometryDropsOddSlicesAndSortsAlongTheNormal)
{
  DS::DicomSeriesChoice choice;
  choice.SeriesInstanceUID = "1.2";
  // Columns along -z: the normal (row x column) is +y, so positions sort by y.
  const std::string o = "1\\0\\0\\0\\0\\-1";
  choice.Files = { Header("s2", "1.2", "CT", "0\\2\\0", o),
                   Header("s0", "1.2", "CT", "0\\0\\0", o),
                   Header("s1", "1.2", "CT", "0\\1\\0", o),
                   Header("odd", "1.2", "CT", "0\\3\\0"),
                   Header("nowhere", "1.2", "CT", "", o) };
  choice.Files[4].ImagePositionPatient.reset();
  choice.Files[0].GantryDetectorTilt = "-12.5";
  std::vector<std::string> notes;
  const auto               stack = DS::MajorityGeometry("f", choice, notes);
  ASSERT_EQ(stack.Slices.size(), 3u);
  for (std::size_t n = 0; n < 3; ++n)
  {
    EXPECT_EQ(stack.Slices[n].Name, "s" + std::to_string(n));
    EXPECT_DOUBLE_EQ(stack.Slices[n].Along, static_cast<double>(n));
  }
  EXPECT_EQ(stack.Normal, (std::array<double, 3>{ 0, 1, 0 }));
  EXPECT_DOUBLE_EQ(stack.GantryTiltTag, -12.5);
  EXPECT_TRUE(AnyContains(notes, "without a usable position, orientation or size (nowhere)"));
  EXPECT_TRUE(AnyContains(notes, "size or orientation differs from the series (odd)"));

  auto unspaced = choice;
  unspaced.Files[1].PixelSpacing = "0\\0.7";
  EXPECT_THROW(DS::MajorityGeometry("f", unspaced, notes), itk::ExceptionObject);
  auto skew = choice;
  for (auto & h : skew.Files)
  {
    h.ImageOrientationPatient = "1\\0\\0\\1\\1\\0";
  }
  EXPECT_THROW(DS::MajorityGeometry("f", skew, notes), itk::ExceptionObject);
}

TEST(DicomSeriesStages, DecodeReadsThePixelsAndDropsUnreadableSlices)
{
  const std::string        folder = Scratch("stage-decode");
  const auto               original = WritePattern(folder, {}, 5);
  const auto               files = Files(folder);
  std::vector<std::string> notes;
  const auto               headers = DS::ScanHeaders(folder, files, DS::ScreenFiles(files), notes);
  auto                     stack = DS::MajorityGeometry(folder, DS::PickSeries(folder, headers, "", notes), notes);
  ASSERT_EQ(stack.Slices.size(), 5u);
  std::ofstream(files[3], std::ios::binary | std::ios::trunc) << "gone"; // after its header was read
  DS::DecodeSlices(folder, stack, notes);
  ASSERT_EQ(stack.Slices.size(), 4u);
  EXPECT_TRUE(AnyContains(notes, "pixels cannot be read"));
  // Slice k of the stack holds the pattern's plane k (k < 3) and k + 1 after the lost one.
  for (std::size_t k = 0; k < 4; ++k)
  {
    const long plane = static_cast<long>(k < 3 ? k : k + 1);
    double     worst = 0.0;
    for (long j = 0; j < 16; ++j)
    {
      for (long i = 0; i < 20; ++i)
      {
        const float v = stack.Slices[k].Pixels->GetPixel({ { i, j } });
        worst = std::max(worst, std::abs(static_cast<double>(v) - Voxel(original, i, j, plane)));
      }
    }
    EXPECT_LE(worst, 1e-3) << k;
  }
}

namespace {
/** Slices at 0, 1, 1, 2, 4 and 5 mm: one duplicate, one missing. */
DS::DicomSliceStack
StackWithADuplicateAndAGap()
{
  return Stack({ Slice("p0", 0.0, 0),
                 Slice("p1", 1.0, 1),
                 Slice("p1b", 1.0, 9),
                 Slice("p2", 2.0, 2),
                 Slice("p4", 4.0, 4),
                 Slice("p5", 5.0, 5) });
}
} // namespace

TEST(DicomSeriesStages, DuplicatesKeepTheFirstSliceAtAPosition)
{
  auto                     stack = StackWithADuplicateAndAGap();
  std::vector<std::string> notes;
  DS::DropDuplicateSlices(stack, notes);
  ASSERT_EQ(stack.Slices.size(), 5u);
  EXPECT_EQ(stack.Slices[1].Name, "p1") << "the first of two at one position is kept";
  EXPECT_TRUE(AnyContains(notes, "1 duplicate slice(s) at a position already read (p1b)"));
}

TEST(DicomSeriesStages, SpacingIsTheMedianStepAndGapsAreReported)
{
  auto                     stack = StackWithADuplicateAndAGap();
  std::vector<std::string> notes;
  stack.Slices.erase(stack.Slices.begin() + 2); // without the duplicate
  const auto grid = DS::MeasureSliceSpacing("f", stack, notes);
  EXPECT_DOUBLE_EQ(grid.Step, 1.0);
  EXPECT_EQ(grid.Count, 6u);
  EXPECT_FALSE(grid.Uniform);
  EXPECT_TRUE(AnyContains(notes, "1 slice(s) missing"));
  EXPECT_THROW(DS::MeasureSliceSpacing("f", Stack({ Slice("only", 0.0, 0) }), notes), itk::ExceptionObject);
}

TEST(DicomSeriesStages, TiltIsMeasuredFromThePositionsInPlane)
{
  std::vector<std::string> notes;
  const auto               straight = DS::MeasureTilt(Stack({ Slice("s0", 0.0, 0), Slice("s1", 1.0, 0) }), notes);
  EXPECT_FALSE(straight.Tilted);
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(straight.U, std::vector<double>(2, 0.0));
  // Positions drifting 0.5 mm along the rows per mm of height: a tilt of atan(0.5).
  const auto tilt =
    DS::MeasureTilt(Stack({ Slice("t0", 0.0, 0, 0.0), Slice("t1", 1.0, 0, 0.5), Slice("t2", 2.0, 0, 1.0) }), notes);
  EXPECT_TRUE(tilt.Tilted);
  EXPECT_EQ(tilt.U, (std::vector<double>{ 0.0, 0.5, 1.0 }));
  EXPECT_EQ(tilt.V, (std::vector<double>{ 0.0, 0.0, 0.0 }));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_TRUE(Contains(notes[0], "(26.5651 degrees)")) << notes[0];
}

TEST(DicomSeriesStages, AssembleInterpolatesBetweenSlicesAndUndoesATilt)
{
  // Two slices 2 mm apart, 0 and 100 HU, on a 1 mm grid: the plane between them is their mean.
  auto stack = Stack({ Slice("a", 10.0, 0.0f), Slice("b", 12.0, 100.0f) });
  stack.Slices[0].Pixels->GetMetaDataDictionary().Set("0010|0010", itk::MetaDataObject<std::string>::New());
  DS::DicomSliceSpacing grid;
  grid.Step = 1.0;
  grid.Count = 3;
  DS::DicomSliceTilt none;
  none.U = none.V = { 0.0, 0.0 };
  auto volume = DS::AssembleVolume(stack, grid, none);
  ASSERT_EQ(volume->GetLargestPossibleRegion().GetSize(), (CTImageType::SizeType{ { 4, 3, 3 } }));
  EXPECT_FLOAT_EQ(Voxel(volume, 2, 1, 0), 0.0f);
  EXPECT_FLOAT_EQ(Voxel(volume, 2, 1, 1), 50.0f);
  EXPECT_FLOAT_EQ(Voxel(volume, 2, 1, 2), 100.0f);
  EXPECT_DOUBLE_EQ(volume->GetOrigin()[2], 10.0);
  EXPECT_DOUBLE_EQ(volume->GetSpacing()[2], 1.0);
  EXPECT_TRUE(volume->GetMetaDataDictionary().HasKey("0010|0010"));
  const auto references = VolumeSliceReferences(volume->GetMetaDataDictionary());
  ASSERT_EQ(references.size(), 2u);
  EXPECT_EQ(references[1].SOPInstanceUID, "b.uid");

  // The second slice's field is one pixel further along the rows: its column 1 lands on the grid's column 0 ...
  auto ramp = Stack({ Slice("r0", 0.0, 0.0f), Slice("r1", 1.0, 0.0f, 1.0) });
  for (long i = 0; i < 4; ++i)
  {
    for (long j = 0; j < 3; ++j)
    {
      ramp.Slices[1].Pixels->SetPixel({ { i, j } }, static_cast<float>(10 * i));
    }
  }
  DS::DicomSliceTilt shifted;
  shifted.Tilted = true;
  shifted.U = { 0.0, 1.0 };
  shifted.V = { 0.0, 0.0 };
  grid.Count = 2;
  volume = DS::AssembleVolume(ramp, grid, shifted);
  EXPECT_FLOAT_EQ(Voxel(volume, 0, 1, 1), -1024.0f) << "... and the grid's column 0 of it lies outside the scan";
  EXPECT_FLOAT_EQ(Voxel(volume, 1, 1, 1), 0.0f);
  EXPECT_FLOAT_EQ(Voxel(volume, 3, 1, 1), 20.0f);
}

TEST(DicomSeriesStages, AssembleTakesTheDecodedPixelsInPlaceWhenEveryPlaneIsOneSlice)
{
  // A regular stack (no slice lost, no gap, no tilt): the volume is the decoded pixels where they lie, and outlives
  // the stack; with one slice lost the planes are copied (and one interpolated) instead.  Both hold the pattern.
  const std::string folder = Scratch("stage-inplace");
  const auto        original = WritePattern(folder, {}, 5);
  const auto        files = Files(folder);
  for (const bool lose : { false, true })
  {
    std::vector<std::string> notes;
    const auto               headers = DS::ScanHeaders(folder, files, DS::ScreenFiles(files), notes);
    auto                     stack = DS::MajorityGeometry(folder, DS::PickSeries(folder, headers, "", notes), notes);
    if (lose)
    {
      stack.Slices.erase(stack.Slices.begin() + 2); // as if its file could not be read
    }
    DS::DecodeSlices(folder, stack, notes);
    DS::DropDuplicateSlices(stack, notes);
    const auto           grid = DS::MeasureSliceSpacing(folder, stack, notes);
    const auto           tilt = DS::MeasureTilt(stack, notes);
    const float * const  store = static_cast<const float *>(stack.PixelStore->Data());
    CTImageType::Pointer volume = DS::AssembleVolume(stack, grid, tilt);
    EXPECT_EQ(volume->GetBufferPointer() == store, !lose) << (lose ? "copied" : "in place");
    stack = DS::DicomSliceStack{}; // the stack and its own hold on the pixels go
    ASSERT_EQ(volume->GetLargestPossibleRegion().GetSize(), original->GetLargestPossibleRegion().GetSize());
    double worst = 0.0;
    for (long k = 0; k < 5; ++k)
    {
      for (long j = 0; j < 16; ++j)
      {
        for (long i = 0; i < 20; ++i)
        {
          const double expected =
            lose && k == 2 ? 0.5 * (Voxel(original, i, j, 1) + Voxel(original, i, j, 3)) : Voxel(original, i, j, k);
          worst = std::max(worst, std::abs(static_cast<double>(Voxel(volume, i, j, k)) - expected));
        }
      }
    }
    EXPECT_LE(worst, 1e-3) << (lose ? "copied" : "in place");
  }
}

TEST(DicomSeriesStages, CTVolumeReaderIsTheReaderAsAPipelineSource)
{
  const std::string folder = Scratch("stage-source");
  WritePattern(folder, {}, 6);
  itksys::SystemTools::RemoveFile(Files(folder)[2]); // a missing slice: one decision to report
  std::string log;
  const auto  direct = Read(folder, &log);
  auto        reader = itk::CTVolumeReader::New();
  reader->SetFileName(folder);
  reader->Update();
  const auto * volume = reader->GetOutput();
  ASSERT_EQ(volume->GetLargestPossibleRegion(), direct->GetLargestPossibleRegion());
  EXPECT_EQ(volume->GetOrigin(), direct->GetOrigin());
  EXPECT_EQ(volume->GetSpacing(), direct->GetSpacing());
  EXPECT_EQ(volume->GetDirection(), direct->GetDirection());
  for (long k = 0; k < 6; ++k)
  {
    EXPECT_EQ(SliceDifference(volume, k, direct, k), 0.0) << k;
  }
  ASSERT_FALSE(reader->GetNotes().empty());
  EXPECT_TRUE(Contains(log, reader->GetNotes().front())) << log;
  EXPECT_EQ(VolumeSliceReferences(volume->GetMetaDataDictionary()).size(), 5u);
  std::ostringstream print;
  reader->Print(print);
  EXPECT_TRUE(Contains(print.str(), "FileName: " + folder));

  auto missing = itk::CTVolumeReader::New();
  EXPECT_THROW(missing->Update(), itk::ExceptionObject);
  missing->SetFileName(folder + "/absent");
  EXPECT_THROW(missing->Update(), itk::ExceptionObject);
}

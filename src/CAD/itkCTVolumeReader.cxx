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
#include "itkCTVolumeReader.h"
#include "itkDicomSeriesStages.h"

#include "itkDicomFileCheck.h"
#include "itkGDCMImageIO.h"
#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkIsolatedProcess.h"
#include "itkMemoryBudget.h"
#include "itkMultiThreaderBase.h"
#include "itksys/Directory.hxx"
#include "itksys/SystemTools.hxx"

#include "gdcmScanner.h"

#include <mutex>
#include "gdcmTrace.h"

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <unistd.h>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

namespace {
/** A file GDCM works on for longer than this without finishing is taken as one it is stuck on
 * (LOC_ISOLATION_IDLE_SECONDS, default 60). */
double
IdleSeconds()
{
  const char * text = std::getenv("LOC_ISOLATION_IDLE_SECONDS");
  const double seconds = text != nullptr ? std::atof(text) : 0.0;
  return seconds > 0.0 ? seconds : 60.0;
}

/** The pixels of a volume that live in the decoder's shared memory (DicomSliceStack::PixelStore): the container keeps
 * the memory for as long as the volume holds it. */
class DecodedPixelStore : public ImportImageContainer<SizeValueType, float>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DecodedPixelStore);
  using Self = DecodedPixelStore;
  using Superclass = ImportImageContainer<SizeValueType, float>;
  using Pointer = SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(DecodedPixelStore, ImportImageContainer);

  void
  Adopt(std::shared_ptr<SharedMemoryBlock> block, SizeValueType pixels)
  {
    m_Block = std::move(block);
    this->SetImportPointer(static_cast<float *>(m_Block->Data()), pixels, false);
  }

protected:
  DecodedPixelStore() = default;
  ~DecodedPixelStore() override = default;

private:
  std::shared_ptr<SharedMemoryBlock> m_Block;
};

/** Runs `work(k)` for k = 0 .. n-1 in child processes (RunIsolated): GDCM 3.0 as Debian builds it asserts (aborts)
 * on many kinds of damaged file, and a file it aborts on must cost the reader that file, not the process.  Returns
 * per item 'o' (done), 'x' (work threw: the item is refused) or 'c' (the child died in it: GDCM aborted or faulted
 * on it, or worked on it for IdleSeconds() without finishing).
 *
 * With `threads` above one the items are first shared out over that many threads of one child (`work` must then be
 * safe to run for different items at once).  Should that child die, which of the items under way killed it is not
 * known: every item not yet done is then run again one at a time, in order, each child taking the items left after
 * a death, so that a death is always charged to the one item that caused it. */
std::vector<char>
RunEachIsolated(std::size_t n, const std::function<void(std::size_t)> & work, unsigned threads = 1)
{
  SharedMemoryBlock block(n);
  auto * const      state = static_cast<volatile char *>(block.Data());
  auto              runOne = [&](std::size_t k) {
    state[k] = 's';
    IsolatedHeartbeat();
    try
    {
      work(k);
      state[k] = 'o';
    }
    catch (const ExceptionObject &)
    {
      state[k] = 'x';
    }
    catch (const std::exception &)
    {
      state[k] = 'x';
    }
  };
  auto finished = [&](std::size_t k) { return state[k] == 'o' || state[k] == 'x'; };
  bool done = false;
  if (threads > 1 && n > 1)
  {
    done = RunIsolated(
             [&] {
               std::atomic<std::size_t> next{ 0 };
               std::vector<std::thread> pool;
               for (unsigned t = 0; t < std::min<std::size_t>(threads, n); ++t)
               {
                 pool.emplace_back([&] {
                   for (std::size_t k = next++; k < n; k = next++)
                   {
                     runOne(k);
                   }
                 });
               }
               for (auto & thread : pool)
               {
                 thread.join();
               }
             },
             IdleSeconds())
             .Completed;
    for (std::size_t k = 0; k < n && !done; ++k)
    {
      state[k] = finished(k) ? state[k] : 0; // under way or not begun: taken again below
    }
  }
  std::size_t next = 0;
  while (!done && next < n)
  {
    const IsolatedOutcome outcome = RunIsolated(
      [&] {
        for (std::size_t k = next; k < n; ++k)
        {
          if (!finished(k))
          {
            runOne(k);
          }
        }
      },
      IdleSeconds());
    if (outcome.Completed)
    {
      break;
    }
    std::size_t k = next;
    while (k < n && state[k] != 's')
    {
      ++k;
    }
    if (k == n)
    {
      // Died between items (cannot happen but by an outside kill): what is not done is refused.
      for (k = next; k < n; ++k)
      {
        state[k] = state[k] == 0 ? 'c' : state[k];
      }
      break;
    }
    state[k] = 'c';
    next = k + 1;
  }
  std::vector<char> result(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    result[k] = state[k];
  }
  return result;
}

CTImageType::Pointer
ReadFileHere(const std::string & path)
{
  ImageIOBase::Pointer io = ImageIOFactory::CreateImageIO(path.c_str(), ImageIOFactory::IOFileModeEnum::ReadMode);
  if (io.IsNull())
  {
    itkGenericExceptionMacro(<< path << ": not an image file ITK can read");
  }
  std::string problem;
  if (std::string(io->GetNameOfClass()) == "GDCMImageIO")
  {
    // What GDCM 3.0 would abort on (see ReadDicomFolder) is refused first.
    if (!DicomElementLengthsFit(path, problem))
    {
      itkGenericExceptionMacro(<< path << ": a damaged DICOM file: " << problem);
    }
    gdcm::Scanner   scanner;
    const gdcm::Tag samples(0x0028, 0x0002);
    scanner.AddTag(samples);
    scanner.Scan({ path });
    const char * value = scanner.GetValue(path.c_str(), samples);
    if (value != nullptr && std::atoi(value) != 1)
    {
      itkGenericExceptionMacro(<< path << ": " << value << " samples per pixel; a grayscale image (1) is needed");
    }
  }
  io->SetFileName(path);
  io->ReadImageInformation();
  if (io->GetNumberOfDimensions() != 3 && !(io->GetNumberOfDimensions() == 4 && io->GetDimensions(3) == 1))
  {
    itkGenericExceptionMacro(<< path << ": a " << io->GetNumberOfDimensions()
                             << "-D image; a 3-D volume (or a DICOM series folder) is needed");
  }
  if (io->GetNumberOfComponents() != 1)
  {
    itkGenericExceptionMacro(<< path << ": pixels have " << io->GetNumberOfComponents()
                             << " components; a scalar volume is needed");
  }
  // The file's own pixels while they are read, and the float volume.
  double voxels = 1.0;
  for (unsigned int d = 0; d < io->GetNumberOfDimensions(); ++d)
  {
    voxels *= static_cast<double>(io->GetDimensions(d));
  }
  CheckMemoryBudget(voxels * (sizeof(float) + static_cast<double>(io->GetComponentSize())),
                    path + ": reading the volume");
  auto reader = ImageFileReader<CTImageType>::New();
  reader->SetFileName(path);
  reader->SetImageIO(io);
  reader->Update();
  return reader->GetOutput();
}

CTImageType::Pointer
ReadFile(const std::string & path)
{
  // A file GDCM may read is read once in a child process first: if GDCM aborts on it, the file is refused.
  if (IsolationAvailable())
  {
    ImageIOBase::Pointer io = ImageIOFactory::CreateImageIO(path.c_str(), ImageIOFactory::IOFileModeEnum::ReadMode);
    if (io.IsNotNull() && std::string(io->GetNameOfClass()) == "GDCMImageIO")
    {
      const IsolatedOutcome trial = RunIsolated([&] { ReadFileHere(path); }, 10.0 * IdleSeconds());
      if (!trial.Completed)
      {
        itkGenericExceptionMacro(<< path << ": a damaged DICOM file: GDCM cannot read it (its reader was "
                                 << trial.Message << ")");
      }
    }
  }
  return ReadFileHere(path);
}


bool
ParseNumbers(const char * text, double * values, unsigned count)
{
  if (text == nullptr)
  {
    return false;
  }
  std::string s(text);
  std::replace(s.begin(), s.end(), '\\', ' ');
  std::istringstream in(s);
  for (unsigned n = 0; n < count; ++n)
  {
    if (!(in >> values[n]) || !std::isfinite(values[n]))
    {
      return false;
    }
  }
  return true;
}

std::string
Trimmed(const char * text)
{
  return TrimDicomValue(text != nullptr ? text : "");
}


std::string
NameList(const std::vector<std::string> & names)
{
  std::string list;
  for (std::size_t n = 0; n < names.size() && n < 3; ++n)
  {
    list += (n ? ", " : "") + itksys::SystemTools::GetFilenameName(names[n]);
  }
  if (names.size() > 3)
  {
    list += ", ...";
  }
  return list;
}

/** The header attributes ScanHeaders reads (DicomFileHeader). */
std::vector<gdcm::Tag>
ScannedTags()
{
  return { gdcm::Tag(0x0020, 0x000e), gdcm::Tag(0x0008, 0x0060), gdcm::Tag(0x0020, 0x0032), gdcm::Tag(0x0020, 0x0037),
           gdcm::Tag(0x0028, 0x0010), gdcm::Tag(0x0028, 0x0011), gdcm::Tag(0x0020, 0x0013), gdcm::Tag(0x0018, 0x1120),
           gdcm::Tag(0x0008, 0x103e), gdcm::Tag(0x0028, 0x0008), gdcm::Tag(0x0028, 0x0002), gdcm::Tag(0x0008, 0x0016),
           gdcm::Tag(0x0008, 0x0018), gdcm::Tag(0x0028, 0x0030) };
}

/** The attributes of `file` that `scanner` (with ScannedTags) read. */
DicomSeries::DicomFileHeader
HeaderOf(const gdcm::Scanner & scanner, const std::string & file)
{
  auto value = [&](std::uint16_t group, std::uint16_t element) -> std::optional<std::string> {
    const char * text = scanner.GetValue(file.c_str(), gdcm::Tag(group, element));
    return text != nullptr ? std::optional<std::string>(text) : std::nullopt;
  };
  DicomSeries::DicomFileHeader h;
  h.File = file;
  h.SeriesInstanceUID = value(0x0020, 0x000e);
  h.Modality = value(0x0008, 0x0060);
  h.SeriesDescription = value(0x0008, 0x103e);
  h.ImagePositionPatient = value(0x0020, 0x0032);
  h.ImageOrientationPatient = value(0x0020, 0x0037);
  h.Rows = value(0x0028, 0x0010);
  h.Columns = value(0x0028, 0x0011);
  h.InstanceNumber = value(0x0020, 0x0013);
  h.GantryDetectorTilt = value(0x0018, 0x1120);
  h.NumberOfFrames = value(0x0028, 0x0008);
  h.SamplesPerPixel = value(0x0028, 0x0002);
  h.PixelSpacing = value(0x0028, 0x0030);
  h.SOPClassUID = value(0x0008, 0x0016);
  h.SOPInstanceUID = value(0x0008, 0x0018);
  return h;
}

/** An attribute's text as GDCM's scanner gives it: null when absent. */
const char *
V(const std::optional<std::string> & value)
{
  return value ? value->c_str() : nullptr;
}

/** Keeps GDCM's own warnings off the console while the reader reports its own decisions. */
class QuietGdcm
{
public:
  QuietGdcm()
      : m_Warning(gdcm::Trace::GetWarningFlag())
  {
    gdcm::Trace::WarningOff();
  }
  ~QuietGdcm() { gdcm::Trace::SetWarning(m_Warning); }
  ITK_DISALLOW_COPY_AND_MOVE(QuietGdcm);

private:
  bool m_Warning;
};

/** While alive, what is written to the standard error file descriptor (by GDCM's codecs, which print straight to
 * it) is held in a temporary file; on destruction it is written out again without the lines GDCM's JPEG codec
 * prints when it hands a 12-bit lossy image from its 8-bit decoder to its 12-bit one, which then decodes it
 * ("Unsupported JPEG data precision 12"): a note of a successful read, not a problem of the series. */
class GdcmCodecStderrFilter
{
public:
  GdcmCodecStderrFilter()
      : m_Lock(Mutex())
  {
    std::fflush(stderr);
    m_Held = std::tmpfile();
    m_Saved = m_Held != nullptr ? ::dup(2) : -1;
    if (m_Saved >= 0 && ::dup2(::fileno(m_Held), 2) < 0)
    {
      ::close(m_Saved);
      m_Saved = -1;
    }
  }
  ~GdcmCodecStderrFilter()
  {
    if (m_Saved >= 0)
    {
      std::fflush(stderr);
      ::dup2(m_Saved, 2);
      ::close(m_Saved);
      std::rewind(m_Held);
      char line[4096];
      while (std::fgets(line, sizeof(line), m_Held) != nullptr)
      {
        if (std::strstr(line, "Unsupported JPEG data precision 12") == nullptr)
        {
          std::fputs(line, stderr);
        }
      }
      std::fflush(stderr);
    }
    if (m_Held != nullptr)
    {
      std::fclose(m_Held);
    }
  }
  ITK_DISALLOW_COPY_AND_MOVE(GdcmCodecStderrFilter);

private:
  /** Standard error is one per process: two folders read at once in two threads take turns (a folder's search may
   * read its sub-folders with the filter held, hence recursive). */
  static std::recursive_mutex &
  Mutex()
  {
    static std::recursive_mutex mutex;
    return mutex;
  }
  std::unique_lock<std::recursive_mutex> m_Lock;
  std::FILE *                            m_Held{ nullptr };
  int                                    m_Saved{ -1 };
};

} // namespace

namespace DicomSeries {

std::vector<std::string>
ListFiles(const std::string & folder, std::vector<std::string> & notes)
{
  auto              log = [&notes](const std::string & message) { notes.push_back(message); };
  itksys::Directory directory;
  if (!directory.Load(folder))
  {
    itkGenericExceptionMacro(<< folder << ": cannot list the folder");
  }
  std::vector<std::string> files, folders;
  bool                     dicomdir = false;
  for (unsigned long n = 0; n < directory.GetNumberOfFiles(); ++n)
  {
    const std::string name = directory.GetFile(n);
    const std::string path = folder + "/" + name;
    if (name == "." || name == "..")
    {
      continue;
    }
    if (itksys::SystemTools::FileIsDirectory(path))
    {
      folders.push_back(path);
    }
    else if (itksys::SystemTools::UpperCase(name) == "DICOMDIR")
    {
      dicomdir = true; // the index of a CD's layout, not a slice
    }
    else
    {
      files.push_back(path);
    }
  }
  if (files.empty() && !folders.empty())
  {
    // A CD or export layout (DICOMDIR beside nested folders of slices, or one folder per series): the files of the
    // sub-folders, a few levels deep, are the candidates; the series are told apart by their UIDs below.
    std::vector<std::pair<std::string, int>> pending;
    for (const auto & f : folders)
    {
      pending.emplace_back(f, 1);
    }
    std::size_t searched = 0;
    while (!pending.empty())
    {
      const auto [sub, depth] = pending.back();
      pending.pop_back();
      itksys::Directory listing;
      if (!listing.Load(sub))
      {
        continue;
      }
      ++searched;
      for (unsigned long n = 0; n < listing.GetNumberOfFiles(); ++n)
      {
        const std::string name = listing.GetFile(n);
        const std::string path = sub + "/" + name;
        if (name == "." || name == ".." || name.front() == '.')
        {
          continue;
        }
        if (itksys::SystemTools::FileIsDirectory(path))
        {
          if (depth < 6 && !itksys::SystemTools::FileIsSymlink(path))
          {
            pending.emplace_back(path, depth + 1);
          }
        }
        else if (itksys::SystemTools::UpperCase(name) != "DICOMDIR")
        {
          files.push_back(path);
        }
      }
    }
    if (!files.empty())
    {
      log(std::string(dicomdir ? "a DICOMDIR and " : "") + "no files at the top: searched " + std::to_string(searched) +
          " sub-folder(s), " + std::to_string(files.size()) + " file(s) found");
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
  {
    itkGenericExceptionMacro(<< folder << ": the folder holds no files"
                             << (folders.empty() ? "" : ", nor do its sub-folders (searched 6 levels deep)"));
  }

  return files;
}

std::vector<std::string>
ScreenFiles(const std::vector<std::string> & files)
{
  const std::vector<gdcm::Tag> tags = ScannedTags();
  // GDCM allocates each element by its declared length: files whose elements do not fit inside them are
  // not handed to it (they count as damaged or as not DICOM below).
  std::vector<std::string> fitting, walkable;
  for (const auto & f : files)
  {
    std::string problem;
    if (DicomElementLengthsFit(f, problem))
    {
      fitting.push_back(f);
    }
  }
  // The scan itself runs first in a child process, file by file: a file GDCM aborts on is left out.
  const std::vector<char> scanned = RunEachIsolated(fitting.size(), [&](std::size_t k) {
    gdcm::Scanner trial;
    for (const auto & t : tags)
    {
      trial.AddTag(t);
    }
    trial.Scan({ fitting[k] });
  });
  for (std::size_t k = 0; k < fitting.size(); ++k)
  {
    if (scanned[k] != 'c')
    {
      walkable.push_back(fitting[k]);
    }
  }
  return walkable;
}

std::vector<DicomFileHeader>
ScanHeaders(const std::string &              folder,
            const std::vector<std::string> & files,
            const std::vector<std::string> & screened,
            std::vector<std::string> &       notes)
{
  auto                         log = [&notes](const std::string & message) { notes.push_back(message); };
  std::vector<std::string>     notDicom, damaged;
  std::vector<DicomFileHeader> headers;
  gdcm::Scanner                scanner;
  for (const auto & t : ScannedTags())
  {
    scanner.AddTag(t);
  }
  scanner.Scan(screened);
  for (const auto & f : files)
  {
    if (!scanner.IsKey(f.c_str()))
    {
      // A file with the DICOM preamble that GDCM cannot parse is damaged (e.g. truncated), not foreign.
      char          magic[132] = {};
      std::ifstream in(f, std::ios::binary);
      in.read(magic, sizeof(magic));
      (in && std::string(magic + 128, 4) == "DICM" ? damaged : notDicom).push_back(f);
      continue;
    }
    headers.push_back(HeaderOf(scanner, f));
  }
  if (!notDicom.empty())
  {
    log("ignored " + std::to_string(notDicom.size()) + " file(s) that are not DICOM (" + NameList(notDicom) + ")");
  }
  if (!damaged.empty())
  {
    log("ignored " + std::to_string(damaged.size()) +
        " damaged DICOM file(s) that cannot be parsed (truncated?: " + NameList(damaged) + ")");
  }
  if (headers.empty())
  {
    itkGenericExceptionMacro(<< folder << ": no DICOM files in this folder");
  }
  return headers;
}

DicomSeriesChoice
PickSeries(const std::string &                  folder,
           const std::vector<DicomFileHeader> & headers,
           const std::string &                  seriesUID,
           std::vector<std::string> &           notes)
{
  auto log = [&notes](const std::string & message) { notes.push_back(message); };
  std::map<std::string, std::vector<const DicomFileHeader *>> bySeries;
  for (const auto & h : headers)
  {
    bySeries[Trimmed(V(h.SeriesInstanceUID))].push_back(&h);
  }
  auto describe = [&](const std::string & uid) {
    const auto &      members = bySeries[uid];
    const std::string modality = Trimmed(V(members.front()->Modality));
    const std::string description = Trimmed(V(members.front()->SeriesDescription));
    return (uid.empty() ? std::string("(no series UID)") : uid) + " (" + (modality.empty() ? "no modality" : modality) +
           ", " + std::to_string(members.size()) + " file(s)" + (description.empty() ? "" : ", '" + description + "'") +
           ")";
  };
  auto isCT = [&](const std::string & uid) { return Trimmed(V(bySeries[uid].front()->Modality)) == "CT"; };

  DicomSeriesChoice choice;
  std::string &     chosen = choice.SeriesInstanceUID;
  if (!seriesUID.empty())
  {
    if (bySeries.count(seriesUID) == 0)
    {
      std::string present;
      for (const auto & s : bySeries)
      {
        present += (present.empty() ? "" : "; ") + describe(s.first);
      }
      itkGenericExceptionMacro(<< folder << ": no series " << seriesUID << " here; series present: " << present);
    }
    chosen = seriesUID;
    if (!isCT(chosen))
    {
      log("series " + describe(chosen) + " is not CT; reading it as asked (values are taken as HU)");
    }
  }
  else
  {
    std::size_t most = 0;
    for (const auto & s : bySeries)
    {
      if (isCT(s.first) && s.second.size() > most)
      {
        most = s.second.size();
        chosen = s.first;
      }
    }
    if (most == 0)
    {
      std::string present;
      for (const auto & s : bySeries)
      {
        present += (present.empty() ? "" : "; ") + describe(s.first);
      }
      itkGenericExceptionMacro(<< folder << ": no CT series here (" << present
                               << "); name one with --series UID to read it anyway");
    }
    if (bySeries.size() > 1)
    {
      std::string others;
      for (const auto & s : bySeries)
      {
        if (s.first != chosen)
        {
          others += (others.empty() ? "" : "; ") + describe(s.first) + (isCT(s.first) ? "" : " [not CT]");
        }
      }
      log(std::to_string(bySeries.size()) + " series; reading " + describe(chosen) +
          ", the CT series with the most slices; skipped: " + others);
    }
  }
  // Grayscale files only: GDCM 3.0 asserts (aborts) on a SamplesPerPixel other than 1, 3 or 4 (found by
  // fuzzing), and a CT slice has one sample per pixel.
  std::vector<DicomFileHeader> & members = choice.Files;
  std::vector<std::string>       colour;
  for (const DicomFileHeader * h : bySeries[chosen])
  {
    double       samples = 1;
    const char * value = V(h->SamplesPerPixel);
    if (value == nullptr || (ParseNumbers(value, &samples, 1) && samples == 1))
    {
      members.push_back(*h);
    }
    else
    {
      colour.push_back(h->File);
    }
  }
  if (!colour.empty())
  {
    log("dropped " + std::to_string(colour.size()) + " file(s) with other than one sample per pixel (" +
        NameList(colour) + ")");
  }
  if (members.empty())
  {
    itkGenericExceptionMacro(<< folder << ": series " << chosen << " holds no grayscale image (SamplesPerPixel 1)");
  }
  return choice;
}

long
MultiFrameCount(const DicomSeriesChoice & choice)
{
  double frames = 1;
  if (choice.Files.size() == 1 && ParseNumbers(V(choice.Files.front().NumberOfFrames), &frames, 1) && frames > 1)
  {
    return static_cast<long>(frames);
  }
  return 0;
}

DicomSliceStack
MajorityGeometry(const std::string & folder, const DicomSeriesChoice & choice, std::vector<std::string> & notes)
{
  auto                                 log = [&notes](const std::string & message) { notes.push_back(message); };
  const std::string &                  chosen = choice.SeriesInstanceUID;
  const std::vector<DicomFileHeader> & members = choice.Files;
  // The in-plane voxel size: without PixelSpacing a reader would take 1 mm and every mark would land in the wrong
  // place.
  {
    std::size_t missing = 0;
    for (const auto & h : members)
    {
      double       spacing[2] = { 0.0, 0.0 };
      const char * value = V(h.PixelSpacing);
      missing +=
        (value == nullptr || !ParseNumbers(value, spacing, 2) || !(spacing[0] > 0.0) || !(spacing[1] > 0.0)) ? 1 : 0;
    }
    if (missing > 0)
    {
      itkGenericExceptionMacro(<< folder << ": series " << chosen << ": " << missing << " of " << members.size()
                               << " file(s) have no valid PixelSpacing (0028,0030); the voxel size is unknown, so the "
                                  "series is not read (a spacing of 1 mm would put every mark in the wrong place)");
    }
  }

  // Headers: position, orientation, size.
  DicomSliceStack           stack;
  std::vector<DicomSlice> & slices = stack.Slices;
  std::vector<std::string>  unplaced;
  double &                  tiltTag = stack.GantryTiltTag;
  stack.SeriesInstanceUID = chosen;
  for (const auto & h : members)
  {
    DicomSlice s;
    s.Name = h.File;
    double rows = 0, columns = 0, instance = 0;
    if (!ParseNumbers(V(h.ImagePositionPatient), s.Position.data(), 3) ||
        !ParseNumbers(V(h.ImageOrientationPatient), s.Orientation.data(), 6) || !ParseNumbers(V(h.Rows), &rows, 1) ||
        !ParseNumbers(V(h.Columns), &columns, 1) || rows < 1 || columns < 1)
    {
      unplaced.push_back(h.File);
      continue;
    }
    s.Rows = static_cast<unsigned>(rows);
    s.Columns = static_cast<unsigned>(columns);
    if (ParseNumbers(V(h.InstanceNumber), &instance, 1))
    {
      s.Instance = static_cast<long>(instance);
    }
    s.SOPClassUID = Trimmed(V(h.SOPClassUID));
    s.SOPInstanceUID = Trimmed(V(h.SOPInstanceUID));
    double tilt = 0;
    if (ParseNumbers(V(h.GantryDetectorTilt), &tilt, 1) && std::abs(tilt) > std::abs(tiltTag))
    {
      tiltTag = tilt;
    }
    slices.push_back(s);
  }
  if (!unplaced.empty())
  {
    log("dropped " + std::to_string(unplaced.size()) + " file(s) without a usable position, orientation or size (" +
        NameList(unplaced) + ")");
  }
  if (slices.empty())
  {
    itkGenericExceptionMacro(<< folder << ": no file of series " << chosen
                             << " has ImagePositionPatient, ImageOrientationPatient, Rows and Columns");
  }
  // The majority geometry (size and orientation); others are dropped.
  {
    std::map<std::string, std::size_t> votes;
    auto                               key = [](const DicomSlice & s) {
      char buffer[256];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "%u %u %.4f %.4f %.4f %.4f %.4f %.4f",
                    s.Rows,
                    s.Columns,
                    s.Orientation[0],
                    s.Orientation[1],
                    s.Orientation[2],
                    s.Orientation[3],
                    s.Orientation[4],
                    s.Orientation[5]);
      return std::string(buffer);
    };
    for (const auto & s : slices)
    {
      ++votes[key(s)];
    }
    const auto               best = std::max_element(votes.begin(), votes.end(), [](const auto & a, const auto & b) {
                        return a.second < b.second;
                      })->first;
    std::vector<std::string> odd;
    std::vector<DicomSlice>  kept;
    for (auto & s : slices)
    {
      (key(s) == best ? kept.push_back(s) : odd.push_back(s.Name));
    }
    if (!odd.empty())
    {
      log("dropped " + std::to_string(odd.size()) + " slice(s) whose size or orientation differs from the series (" +
          NameList(odd) + ")");
    }
    slices.swap(kept);
  }
  std::array<double, 3> & row = stack.Row;
  std::array<double, 3> & column = stack.Column;
  row = { slices[0].Orientation[0], slices[0].Orientation[1], slices[0].Orientation[2] };
  column = { slices[0].Orientation[3], slices[0].Orientation[4], slices[0].Orientation[5] };
  auto normalize = [](std::array<double, 3> & v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0)
    {
      for (auto & x : v)
      {
        x /= n;
      }
    }
    return n;
  };
  if (normalize(row) < 1e-6 || normalize(column) < 1e-6 ||
      std::abs(row[0] * column[0] + row[1] * column[1] + row[2] * column[2]) > 1e-3)
  {
    itkGenericExceptionMacro(<< folder << ": ImageOrientationPatient of series " << chosen
                             << " is not two orthogonal unit vectors");
  }
  std::array<double, 3> & normal = stack.Normal;
  normal = { row[1] * column[2] - row[2] * column[1],
             row[2] * column[0] - row[0] * column[2],
             row[0] * column[1] - row[1] * column[0] };
  for (auto & s : slices)
  {
    s.Along = s.Position[0] * normal[0] + s.Position[1] * normal[1] + s.Position[2] * normal[2];
  }
  std::stable_sort(slices.begin(), slices.end(), [](const DicomSlice & a, const DicomSlice & b) {
    return a.Along < b.Along || (a.Along == b.Along && a.Instance < b.Instance);
  });
  return stack;
}

void
DecodeSlices(const std::string & folder, DicomSliceStack & stack, std::vector<std::string> & notes)
{
  auto                      log = [&notes](const std::string & message) { notes.push_back(message); };
  std::vector<DicomSlice> & slices = stack.Slices;
  // Pixels (HU through the rescale tags); unreadable slices are dropped.  Held twice at the end: the
  // slices as read (float) and the assembled volume.
  CheckMemoryBudget(2.0 * sizeof(float) * static_cast<double>(slices.size()) * slices[0].Rows * slices[0].Columns,
                    folder + ": reading " + std::to_string(slices.size()) + " slices of " +
                      std::to_string(slices[0].Columns) + " x " + std::to_string(slices[0].Rows));
  // The slices are decoded in a child process (RunEachIsolated) into memory shared with it; a slice GDCM
  // aborts on is dropped like an unreadable one.  The first good slice is read here too, for its spacing
  // and DICOM attributes.
  const std::size_t slicePixels = static_cast<std::size_t>(slices[0].Rows) * slices[0].Columns;
  stack.PixelStore = std::make_shared<SharedMemoryBlock>(slices.size() * slicePixels * sizeof(float));
  auto * const decodedPixels = static_cast<float *>(stack.PixelStore->Data());
  auto         readSlice = [](const std::string & name, unsigned columns, unsigned rows) {
    auto reader = ImageFileReader<Image<float, 2>>::New();
    reader->SetImageIO(GDCMImageIO::New());
    reader->SetFileName(name);
    reader->Update();
    Image<float, 2>::Pointer pixels = reader->GetOutput();
    const auto               size = pixels->GetLargestPossibleRegion().GetSize();
    if (size[0] != columns || size[1] != rows)
    {
      itkGenericExceptionMacro(<< name << ": " << size[0] << " x " << size[1] << " pixels, the header says " << columns
                               << " x " << rows);
    }
    return pixels;
  };
  // Each slice is decoded by its own reader into its own place: the slices are shared out over the threads.
  const std::vector<char> read = RunEachIsolated(
    slices.size(),
    [&](std::size_t k) {
      const auto pixels = readSlice(slices[k].Name, slices[k].Columns, slices[k].Rows);
      std::copy_n(pixels->GetBufferPointer(), slicePixels, decodedPixels + k * slicePixels);
    },
    MultiThreaderBase::GetGlobalDefaultNumberOfThreads());
  {
    std::vector<std::string> broken, aborted;
    std::vector<DicomSlice>  kept;
    for (std::size_t k = 0; k < slices.size(); ++k)
    {
      auto & s = slices[k];
      if (read[k] != 'o')
      {
        (read[k] == 'c' ? aborted : broken).push_back(s.Name);
        continue;
      }
      if (kept.empty())
      {
        try
        {
          s.Pixels = readSlice(s.Name, s.Columns, s.Rows);
        }
        catch (const ExceptionObject &)
        {
          broken.push_back(s.Name);
          continue;
        }
      }
      else
      {
        s.Pixels = Image<float, 2>::New();
        s.Pixels->SetRegions(kept.front().Pixels->GetLargestPossibleRegion());
        s.Pixels->GetPixelContainer()->SetImportPointer(decodedPixels + k * slicePixels, slicePixels, false);
      }
      s.StoreIndex = static_cast<long>(k);
      kept.push_back(s);
    }
    if (!broken.empty())
    {
      log("dropped " + std::to_string(broken.size()) +
          " slice(s) whose pixels cannot be read (truncated or damaged: " + NameList(broken) + ")");
    }
    if (!aborted.empty())
    {
      log("dropped " + std::to_string(aborted.size()) + " damaged slice(s) that GDCM's reader aborts or hangs on (" +
          NameList(aborted) + ")");
    }
    slices.swap(kept);
  }
}

void
DropDuplicateSlices(DicomSliceStack & stack, std::vector<std::string> & notes)
{
  auto                      log = [&notes](const std::string & message) { notes.push_back(message); };
  std::vector<DicomSlice> & slices = stack.Slices;
  // Duplicates: slices at the same position; the first (lowest InstanceNumber, then name) is kept.
  {
    std::vector<std::string> duplicates;
    std::vector<DicomSlice>  kept;
    for (auto & s : slices)
    {
      if (!kept.empty() && std::abs(s.Along - kept.back().Along) < 1e-3)
      {
        duplicates.push_back(s.Name);
        continue;
      }
      kept.push_back(s);
    }
    if (!duplicates.empty())
    {
      log("dropped " + std::to_string(duplicates.size()) + " duplicate slice(s) at a position already read (" +
          NameList(duplicates) + ")");
    }
    slices.swap(kept);
  }
}

DicomSliceSpacing
MeasureSliceSpacing(const std::string & folder, const DicomSliceStack & stack, std::vector<std::string> & notes)
{
  auto                            log = [&notes](const std::string & message) { notes.push_back(message); };
  const std::vector<DicomSlice> & slices = stack.Slices;
  if (slices.size() < 2)
  {
    itkGenericExceptionMacro(<< folder << ": series " << stack.SeriesInstanceUID << " has " << slices.size()
                             << " usable slice(s); a volume needs at least 2");
  }

  // Slice spacing: the median step between positions.
  std::vector<double> steps;
  for (std::size_t n = 1; n < slices.size(); ++n)
  {
    steps.push_back(slices[n].Along - slices[n - 1].Along);
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double dz = sorted[sorted.size() / 2];
  const double tolerance = 0.01 * dz + 1e-3;
  bool         uniform = true;
  long         missing = 0;
  double       smallest = steps[0], largest = steps[0];
  for (const double step : steps)
  {
    smallest = std::min(smallest, step);
    largest = std::max(largest, step);
    if (std::abs(step - dz) > tolerance)
    {
      uniform = false;
      const double ratio = step / dz;
      if (ratio > 1.5 && std::abs(ratio - std::round(ratio)) * dz < tolerance)
      {
        missing += static_cast<long>(std::round(ratio)) - 1;
      }
    }
  }
  const auto count = static_cast<unsigned>(std::floor((slices.back().Along - slices.front().Along) / dz + 0.01)) + 1;
  if (!uniform)
  {
    std::ostringstream message;
    if (missing > 0)
    {
      message << missing << " slice(s) missing (gaps in the positions); ";
    }
    message << "slice spacing varies from " << smallest << " to " << largest << " mm; resampled onto " << count
            << " slices " << dz << " mm apart (the median step) by linear interpolation between neighbours";
    log(message.str());
  }
  if (count > 100000)
  {
    itkGenericExceptionMacro(<< folder << ": slice positions span " << count << " steps of " << dz
                             << " mm; not a volume");
  }
  DicomSliceSpacing result;
  result.Step = dz;
  result.Count = count;
  result.Uniform = uniform;
  return result;
}

DicomSliceTilt
MeasureTilt(const DicomSliceStack & stack, std::vector<std::string> & notes)
{
  auto                            log = [&notes](const std::string & message) { notes.push_back(message); };
  const std::vector<DicomSlice> & slices = stack.Slices;
  const std::array<double, 3> &   row = stack.Row;
  const std::array<double, 3> &   column = stack.Column;
  const double                    tiltTag = stack.GantryTiltTag;
  // In-plane drift of the positions from slice to slice: a gantry tilt (or a sheared stack).
  const auto &        first = slices.front();
  DicomSliceTilt      result;
  std::vector<double> u(slices.size()), v(slices.size());
  double              drift = 0.0;
  for (std::size_t n = 0; n < slices.size(); ++n)
  {
    std::array<double, 3> d;
    for (unsigned r = 0; r < 3; ++r)
    {
      d[r] = slices[n].Position[r] - first.Position[r];
    }
    u[n] = d[0] * row[0] + d[1] * row[1] + d[2] * row[2];
    v[n] = d[0] * column[0] + d[1] * column[1] + d[2] * column[2];
    drift = std::max(drift, std::hypot(u[n], v[n]));
  }
  const auto spacing2 = first.Pixels->GetSpacing();
  const bool tilted = drift > 0.05 * std::min(spacing2[0], spacing2[1]);
  result.Tilted = tilted;
  if (tilted || std::abs(tiltTag) > 1e-3)
  {
    const double       span = slices.back().Along - first.Along;
    const double       angle = std::atan2(std::hypot(u.back(), v.back()), span) * 180.0 / 3.14159265358979323846;
    std::ostringstream message;
    message << "gantry tilt: GantryDetectorTilt " << tiltTag << " degrees, slice positions drift " << drift
            << " mm in-plane over the series (" << angle << " degrees)";
    if (tilted)
    {
      message << "; resampled every slice onto the orthogonal grid of the first (bilinear, -1024 HU outside)";
    }
    else
    {
      message << "; the positions are already orthogonal, nothing to correct";
    }
    log(message.str());
  }
  if (tilted)
  {
    result.U = std::move(u);
    result.V = std::move(v);
  }
  else
  {
    result.U.assign(slices.size(), 0.0);
    result.V.assign(slices.size(), 0.0);
  }
  return result;
}

CTImageType::Pointer
AssembleVolume(DicomSliceStack & stack, const DicomSliceSpacing & grid, const DicomSliceTilt & tilt)
{
  std::vector<DicomSlice> &     slices = stack.Slices;
  const std::array<double, 3> & row = stack.Row;
  const std::array<double, 3> & column = stack.Column;
  const std::array<double, 3> & normal = stack.Normal;
  const DicomSlice &            first = slices.front();
  const auto                    spacing2 = first.Pixels->GetSpacing();
  const double                  dz = grid.Step;
  const unsigned                count = grid.Count;
  const bool                    tilted = tilt.Tilted;
  const std::vector<double> &   u = tilt.U;
  const std::vector<double> &   v = tilt.V;
  // Assemble the volume.
  auto                  image = CTImageType::New();
  CTImageType::SizeType size{ { first.Columns, first.Rows, count } };
  image->SetRegions(size);
  CTImageType::SpacingType spacing;
  spacing[0] = spacing2[0];
  spacing[1] = spacing2[1];
  spacing[2] = dz;
  image->SetSpacing(spacing);
  CTImageType::PointType     origin;
  CTImageType::DirectionType direction;
  for (unsigned r = 0; r < 3; ++r)
  {
    origin[r] = first.Position[r];
    direction(r, 0) = row[r];
    direction(r, 1) = column[r];
    direction(r, 2) = normal[r];
  }
  image->SetOrigin(origin);
  image->SetDirection(direction);
  // Which slices make each plane of the volume: slice a alone (w 0), slice a + 1 alone (w 1), or both.
  std::vector<std::size_t> from(count);
  std::vector<double>      weight(count);
  for (std::size_t a = 0, k = 0; k < count; ++k)
  {
    const double z = first.Along + dz * static_cast<double>(k);
    while (a + 2 < slices.size() && slices[a + 1].Along <= z + 1e-6)
    {
      ++a;
    }
    double w = (z - slices[a].Along) / (slices[a + 1].Along - slices[a].Along);
    w = std::min(1.0, std::max(0.0, w));
    if (w < 1e-4)
    {
      w = 0.0;
    }
    if (w > 1.0 - 1e-4)
    {
      w = 1.0;
    }
    from[k] = a;
    weight[k] = w;
  }
  // When every plane is one slice as decoded, in the order the slices were decoded (a stack with no slice dropped,
  // no duplicate, no gap and no tilt: the usual series), the volume takes the decoded pixels where they are.
  const std::size_t plane = static_cast<std::size_t>(first.Columns) * first.Rows;
  bool              inPlace = !tilted && stack.PixelStore != nullptr &&
                 stack.PixelStore->Size() >= static_cast<std::size_t>(count) * plane * sizeof(float);
  for (std::size_t k = 0; k < count && inPlace; ++k)
  {
    const std::size_t source = weight[k] == 0.0 ? from[k] : (weight[k] == 1.0 ? from[k] + 1 : slices.size());
    inPlace = source < slices.size() && slices[source].StoreIndex == static_cast<long>(k);
  }
  if (inPlace)
  {
    auto pixels = DecodedPixelStore::New();
    pixels->Adopt(stack.PixelStore, static_cast<SizeValueType>(count) * plane);
    image->SetPixelContainer(pixels);
  }
  else
  {
    image->Allocate();
  }
  // The first slice's DICOM attributes (patient, study and series identifiers, ...) travel with the volume
  // (taken now: the slices' pixels are released as the volume is filled).
  image->SetMetaDataDictionary(first.Pixels->GetMetaDataDictionary());
  // Which instances the volume was made of, in slice order (the references a structured report needs).
  {
    std::string classes, instances;
    for (std::size_t n = 0; n < slices.size(); ++n)
    {
      classes += (n ? "\\" : "") + slices[n].SOPClassUID;
      instances += (n ? "\\" : "") + slices[n].SOPInstanceUID;
    }
    EncapsulateMetaData<std::string>(image->GetMetaDataDictionary(), SliceSOPClassUIDsKey, classes);
    EncapsulateMetaData<std::string>(image->GetMetaDataDictionary(), SliceSOPInstanceUIDsKey, instances);
  }
  float * out = image->GetBufferPointer();
  auto    sample = [&](std::size_t n, double x, double y) -> double {
    // Bilinear in slice n at pixel coordinates (x, y); -1024 outside (a thousandth of a pixel of slack).
    const double xm = first.Columns - 1.0, ym = first.Rows - 1.0;
    if (!(x > -1e-3 && y > -1e-3 && x < xm + 1e-3 && y < ym + 1e-3))
    {
      return -1024.0;
    }
    x = std::min(std::max(x, 0.0), xm);
    y = std::min(std::max(y, 0.0), ym);
    const auto     x0 = static_cast<unsigned>(std::min(std::floor(x), std::max(xm - 1.0, 0.0)));
    const auto     y0 = static_cast<unsigned>(std::min(std::floor(y), std::max(ym - 1.0, 0.0)));
    const unsigned x1 = std::min(x0 + 1, first.Columns - 1), y1 = std::min(y0 + 1, first.Rows - 1);
    const double   fx = x - x0, fy = y - y0;
    const float *  p = slices[n].Pixels->GetBufferPointer();
    const auto     at = [&](unsigned xx, unsigned yy) {
      return static_cast<double>(p[static_cast<std::size_t>(yy) * first.Columns + xx]);
    };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
  };
  for (unsigned k = 0; k < count && !inPlace; ++k)
  {
    const std::size_t a = from[k];
    const double      w = weight[k];
    for (std::size_t n = k == 0 ? 0 : from[k - 1]; n < a; ++n)
    {
      slices[n].Pixels = nullptr; // no longer needed
    }
    float * dst = out + plane * k;
    if (!tilted && (w == 0.0 || w == 1.0))
    {
      const float * src = slices[w == 0.0 ? a : a + 1].Pixels->GetBufferPointer();
      std::copy(src, src + plane, dst);
      continue;
    }
    for (unsigned j = 0; j < first.Rows; ++j)
    {
      for (unsigned i = 0; i < first.Columns; ++i)
      {
        double value = 0.0;
        for (int side = 0; side < 2; ++side)
        {
          const double weight = side == 0 ? 1.0 - w : w;
          if (weight == 0.0)
          {
            continue;
          }
          const std::size_t n = a + static_cast<std::size_t>(side);
          value += weight * sample(n, i - u[n] / spacing2[0], j - v[n] / spacing2[1]);
        }
        dst[static_cast<std::size_t>(j) * first.Columns + i] = static_cast<float>(value);
      }
    }
  }
  return image;
}

} // end namespace DicomSeries

namespace {
CTImageType::Pointer
ReadDicomFolder(const std::string & folder, const CTReadOptions & options, std::vector<std::string> & notes)
{
  using namespace DicomSeries;
  std::unique_ptr<GdcmCodecStderrFilter> codecNotes;
  if (options.HoldCodecNotes)
  {
    codecNotes = std::make_unique<GdcmCodecStderrFilter>();
  }
  QuietGdcm quiet;

  const std::vector<std::string>     files = ListFiles(folder, notes);
  const std::vector<std::string>     screened = ScreenFiles(files);
  const std::vector<DicomFileHeader> headers = ScanHeaders(folder, files, screened, notes);
  const DicomSeriesChoice            choice = PickSeries(folder, headers, options.SeriesUID, notes);
  if (const long frames = MultiFrameCount(choice))
  {
    // A single multi-frame file is a volume by itself.
    notes.push_back("series " + choice.SeriesInstanceUID + " is one multi-frame file (" + std::to_string(frames) +
                    " frames); reading it as a volume");
    return ReadFile(choice.Files.front().File);
  }
  DicomSliceStack stack = MajorityGeometry(folder, choice, notes);
  DecodeSlices(folder, stack, notes);
  DropDuplicateSlices(stack, notes);
  const DicomSliceSpacing spacing = MeasureSliceSpacing(folder, stack, notes);
  const DicomSliceTilt    tilt = MeasureTilt(stack, notes);
  return AssembleVolume(stack, spacing, tilt);
}
} // namespace

std::vector<CTSliceReference>
VolumeSliceReferences(const MetaDataDictionary & dictionary)
{
  auto text = [&dictionary](const char * key) {
    std::string value;
    ExposeMetaData<std::string>(dictionary, key, value);
    return value;
  };
  auto split = [](const std::string & list) {
    std::vector<std::string> parts;
    std::size_t              start = 0;
    while (true)
    {
      const std::size_t end = list.find('\\', start);
      parts.push_back(Trimmed(list.substr(start, end == std::string::npos ? std::string::npos : end - start).c_str()));
      if (end == std::string::npos)
      {
        return parts;
      }
      start = end + 1;
    }
  };
  std::vector<CTSliceReference> references;
  const std::string             instances = text(SliceSOPInstanceUIDsKey);
  if (!instances.empty())
  {
    const auto uids = split(instances);
    const auto classes = split(text(SliceSOPClassUIDsKey));
    for (std::size_t n = 0; n < uids.size(); ++n)
    {
      references.push_back({ n < classes.size() ? classes[n] : std::string(), uids[n] });
    }
    return references;
  }
  const std::string single = Trimmed(text("0008|0018").c_str());
  if (!single.empty())
  {
    references.push_back({ Trimmed(text("0008|0016").c_str()), single });
  }
  return references;
}

CTImageType::Pointer
ReadCTVolume(const std::string & path, const CTReadOptions & options)
{
  // Every failure is one line: ITK's prefixes and line breaks removed, the path in front, and the
  // decisions taken before the failure appended.
  auto fail = [&path](std::string what, const std::vector<std::string> & notes) {
    const std::string prefix = "ITK ERROR: ";
    for (std::size_t at = what.find(prefix); at != std::string::npos; at = what.find(prefix))
    {
      what.erase(at, prefix.size());
    }
    std::replace(what.begin(), what.end(), '\n', ' ');
    while (!what.empty() && what.back() == ' ')
    {
      what.pop_back();
    }
    if (what.find(path) == std::string::npos)
    {
      what = path + ": " + what;
    }
    for (std::size_t n = 0; n < notes.size(); ++n)
    {
      what += (n == 0 ? " (" : "; ") + notes[n] + (n + 1 == notes.size() ? ")" : "");
    }
    throw ExceptionObject(__FILE__, __LINE__, what, ITK_LOCATION);
  };
  std::vector<std::string> notes;
  if (!itksys::SystemTools::FileExists(path))
  {
    fail(path + ": no such file or folder", notes);
  }
  CTImageType::Pointer image;
  try
  {
    image = itksys::SystemTools::FileIsDirectory(path) ? ReadDicomFolder(path, options, notes) : ReadFile(path);
  }
  catch (const ExceptionObject & e)
  {
    fail(e.GetDescription(), notes);
  }
  if (options.Log != nullptr)
  {
    for (const auto & note : notes)
    {
      *options.Log << path << ": " << note << std::endl;
    }
  }
  return image;
}

} // end namespace Dicom
} // end namespace LinesOfCurvature

void
CTVolumeReader::GenerateOutputInformation()
{
  if (m_FileName.empty())
  {
    itkExceptionMacro(<< "no file or DICOM folder to read (SetFileName)");
  }
  // Called by the pipeline when this reader was modified since its output's information was last made.
  {
    std::ostringstream              log;
    LinesOfCurvature::CTReadOptions options;
    options.SeriesUID = m_SeriesInstanceUID;
    options.HoldCodecNotes = m_HoldCodecNotes;
    options.Log = &log;
    m_Notes.clear();
    m_Volume = LinesOfCurvature::ReadCTVolume(m_FileName, options);
    // ReadCTVolume writes each note after the path and ": ".
    const std::string  prefix = m_FileName + ": ";
    std::istringstream lines(log.str());
    for (std::string line; std::getline(lines, line);)
    {
      m_Notes.push_back(line.compare(0, prefix.size(), prefix) == 0 ? line.substr(prefix.size()) : line);
    }
  }
  OutputImageType * output = this->GetOutput();
  output->CopyInformation(m_Volume);
  output->SetLargestPossibleRegion(m_Volume->GetLargestPossibleRegion());
  output->SetMetaDataDictionary(m_Volume->GetMetaDataDictionary());
}

void
CTVolumeReader::GenerateData()
{
  OutputImageType * output = this->GetOutput();
  output->SetBufferedRegion(m_Volume->GetBufferedRegion());
  output->SetPixelContainer(m_Volume->GetPixelContainer());
  output->SetMetaDataDictionary(m_Volume->GetMetaDataDictionary());
  m_Volume = nullptr; // the output owns the pixels now; a later read starts afresh
  this->UpdateProgress(1.0f);
}

void
CTVolumeReader::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << m_FileName << std::endl;
  os << indent << "SeriesInstanceUID: " << m_SeriesInstanceUID << std::endl;
  os << indent << "HoldCodecNotes: " << (m_HoldCodecNotes ? "On" : "Off") << std::endl;
  os << indent << "Notes: " << m_Notes.size() << std::endl;
  os << indent << "Volume: " << (m_Volume.IsNull() ? "none held" : "read, not yet handed on") << std::endl;
}

} // end namespace itk

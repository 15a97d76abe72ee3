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
#include "itkOutputFolderPolicy.h"
#include "itkJsonValue.h"
#include "itkMacro.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <csignal>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace itk {
namespace LinesOfCurvature {
inline namespace Output {

const char * const OutputManifestFileName = ".polyp-cad-manifest.json";

namespace {
namespace fs = std::filesystem;

/** An entry of a manifest: relative, '/'-separated, no empty, "." or ".." component; one trailing '/'
 * (a folder) at most. */
bool
ValidEntry(const std::string & entry)
{
  if (entry.empty() || entry.front() == '/' || entry.find('\0') != std::string::npos)
  {
    return false;
  }
  const std::string  body = entry.back() == '/' ? entry.substr(0, entry.size() - 1) : entry;
  std::istringstream in(body);
  std::string        part;
  std::size_t        parts = 0;
  while (std::getline(in, part, '/'))
  {
    if (part.empty() || part == "." || part == "..")
    {
      return false;
    }
    ++parts;
  }
  return parts > 0 && body.back() != '/';
}

std::string
Strip(const std::string & entry)
{
  return !entry.empty() && entry.back() == '/' ? entry.substr(0, entry.size() - 1) : entry;
}

/** "a, b, c and 4 more". */
std::string
NameList(const std::vector<std::string> & names)
{
  std::string list;
  for (std::size_t n = 0; n < names.size() && n < 3; ++n)
  {
    list += (n ? ", " : "") + names[n];
  }
  if (names.size() > 3)
  {
    list += " and " + std::to_string(names.size() - 3) + " more";
  }
  return list;
}

bool
Exists(const fs::path & p)
{
  std::error_code error;
  return fs::exists(fs::symlink_status(p, error));
}

bool
IsRealDirectory(const fs::path & p)
{
  std::error_code error;
  return fs::is_directory(fs::symlink_status(p, error));
}

/** Whether `a` is a proper ancestor of `b` (both canonical). */
bool
IsAncestor(const fs::path & a, const fs::path & b)
{
  auto ai = a.begin();
  auto bi = b.begin();
  for (; ai != a.end(); ++ai, ++bi)
  {
    if (bi == b.end() || *ai != *bi)
    {
      return false;
    }
  }
  return bi != b.end();
}

bool
Equivalent(const fs::path & a, const fs::path & b)
{
  std::error_code error;
  return fs::exists(a, error) && fs::exists(b, error) && fs::equivalent(a, b, error) && !error;
}

/** Every entry under `root` (relative, folders with a trailing '/'), not following symbolic links. */
void
ListEntries(const fs::path & root, const std::string & relative, std::vector<std::string> & out)
{
  std::error_code          error;
  std::vector<std::string> names;
  for (const auto & entry : fs::directory_iterator(root / relative, error))
  {
    names.push_back(entry.path().filename().string());
  }
  if (error)
  {
    itkGenericExceptionMacro(<< (root / relative).string() << ": cannot list the folder (" << error.message() << ")");
  }
  std::sort(names.begin(), names.end());
  for (const auto & name : names)
  {
    const std::string entry = relative + name;
    if (IsRealDirectory(root / entry))
    {
      out.push_back(entry + "/");
      ListEntries(root, entry + "/", out);
    }
    else
    {
      out.push_back(entry);
    }
  }
}

std::string
ReadSmallFile(const fs::path & file)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
  {
    itkGenericExceptionMacro(<< file.string() << ": cannot open (" << std::strerror(errno) << ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void
WriteWholeFile(const fs::path & file, const std::string & text)
{
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out)
  {
    itkGenericExceptionMacro(<< file.string() << ": cannot write (" << std::strerror(errno) << ")");
  }
}

/** rename() that never replaces: fails with EEXIST when `to` exists (RENAME_NOREPLACE, or a check where the
 * file system does not support it).  Returns 0 or the errno. */
int
RenameNoReplace(const fs::path & from, const fs::path & to)
{
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0)
  {
    return 0;
  }
  if (errno != EINVAL && errno != ENOSYS)
  {
    return errno;
  }
  if (Exists(to))
  {
    return EEXIST;
  }
  return ::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
}

/** An exclusive advisory lock on a folder (flock on the folder itself) for the lifetime of the object:
 * commits of polyp-cad processes into the same parent folder take turns. */
class FolderLock
{
public:
  explicit FolderLock(const fs::path & folder)
  {
    m_Descriptor = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (m_Descriptor >= 0)
    {
      while (::flock(m_Descriptor, LOCK_EX) != 0 && errno == EINTR)
      {}
    }
  }
  ~FolderLock()
  {
    if (m_Descriptor >= 0)
    {
      ::close(m_Descriptor); // releases the lock
    }
  }
  ITK_DISALLOW_COPY_AND_MOVE(FolderLock);

private:
  int m_Descriptor{ -1 };
};

/** The steps of a commit into an existing folder, undone in reverse order when a later one fails. */
class MoveJournal
{
public:
  explicit MoveJournal(std::string name)
      : m_Name(std::move(name))
  {}
  void
  Move(const fs::path & from, const fs::path & to, const std::string & what)
  {
    const int error = RenameNoReplace(from, to);
    if (error != 0)
    {
      itkGenericExceptionMacro(<< m_Name << ": cannot move " << what << " (" << std::strerror(error)
                               << "); the folder is left as it was");
    }
    m_Steps.push_back({ Kind::Moved, from, to });
  }
  void
  RemoveFolderIfEmpty(const fs::path & folder)
  {
    if (::rmdir(folder.c_str()) == 0)
    {
      m_Steps.push_back({ Kind::RemovedFolder, folder, {} });
    }
  }
  /** Returns whether every step was undone. */
  bool
  Undo()
  {
    bool undone = true;
    for (auto s = m_Steps.rbegin(); s != m_Steps.rend(); ++s)
    {
      switch (s->What)
      {
        case Kind::Moved:
          undone = ::rename(s->To.c_str(), s->From.c_str()) == 0 && undone;
          break;
        case Kind::RemovedFolder:
          undone = ::mkdir(s->From.c_str(), 0777) == 0 && undone;
          break;
      }
    }
    m_Steps.clear();
    return undone;
  }

private:
  enum class Kind
  {
    Moved,
    RemovedFolder
  };
  struct Step
  {
    Kind     What;
    fs::path From;
    fs::path To;
  };
  std::string       m_Name;
  std::vector<Step> m_Steps;
};

/** Moves the new result's entries under `relative` into the target: a folder absent there moves whole,
 * a folder present there is merged into, a file moves (never onto an existing one). */
void
MoveEntriesIn(const fs::path & temporary, const fs::path & target, const std::string & relative, MoveJournal & journal)
{
  std::vector<std::string> entries;
  std::error_code          error;
  for (const auto & entry : fs::directory_iterator(temporary / relative, error))
  {
    entries.push_back(entry.path().filename().string());
  }
  std::sort(entries.begin(), entries.end());
  for (const auto & name : entries)
  {
    const std::string entry = relative + name;
    if (relative.empty() && name == OutputManifestFileName)
    {
      continue; // moved last
    }
    if (IsRealDirectory(temporary / entry) && IsRealDirectory(target / entry))
    {
      MoveEntriesIn(temporary, target, entry + "/", journal);
      continue;
    }
    journal.Move(temporary / entry, target / entry, entry);
  }
}
} // namespace

std::string
OutputManifest::ToJson() const
{
  JsonValue json = JsonValue::MakeObject();
  json.Set("program", JsonValue::MakeString(Program));
  json.Set("version", JsonValue::MakeString(Version));
  json.Set("command", JsonValue::MakeString(Command));
  JsonValue arguments = JsonValue::MakeArray();
  for (const auto & a : Arguments)
  {
    arguments.Append(JsonValue::MakeString(a));
  }
  json.Set("command_line", arguments);
  json.Set("input", JsonValue::MakeString(Input));
  json.Set("series_instance_uid", JsonValue::MakeString(SeriesInstanceUID));
  json.Set("study_instance_uid", JsonValue::MakeString(StudyInstanceUID));
  json.Set("complete", JsonValue::MakeBoolean(Complete));
  JsonValue entries = JsonValue::MakeArray();
  for (const auto & e : Entries)
  {
    entries.Append(JsonValue::MakeString(e));
  }
  json.Set("entries", entries);
  return json.Write() + "\n";
}

OutputManifest
OutputManifest::FromJson(const std::string & text, const std::string & source)
{
  const JsonValue json = ParseJson(text, source);
  if (!json.IsObject())
  {
    itkGenericExceptionMacro(<< source << ": not a manifest (expected a JSON object)");
  }
  OutputManifest manifest;
  const auto     optional = [&](const char * key, std::string & value) {
    if (json.Has(key))
    {
      value = json.Get(key, source).AsString(source + ": " + key);
    }
  };
  manifest.Program = json.Get("program", source).AsString(source + ": program");
  manifest.Command = json.Get("command", source).AsString(source + ": command");
  optional("version", manifest.Version);
  optional("input", manifest.Input);
  optional("series_instance_uid", manifest.SeriesInstanceUID);
  optional("study_instance_uid", manifest.StudyInstanceUID);
  if (json.Has("complete"))
  {
    manifest.Complete = json.Get("complete", source).AsBoolean(source + ": complete");
  }
  if (json.Has("command_line"))
  {
    for (const auto & a : json.Get("command_line", source).AsArray(source + ": command_line"))
    {
      manifest.Arguments.push_back(a.AsString(source + ": command_line"));
    }
  }
  std::set<std::string> entries;
  for (const auto & e : json.Get("entries", source).AsArray(source + ": entries"))
  {
    const std::string & entry = e.AsString(source + ": entries");
    if (!ValidEntry(entry))
    {
      itkGenericExceptionMacro(<< source << ": the entry \"" << entry << "\" does not name a path inside the folder");
    }
    if (entry != OutputManifestFileName)
    {
      entries.insert(entry);
    }
  }
  manifest.Entries.assign(entries.begin(), entries.end());
  return manifest;
}

bool
OutputManifest::SameInputAs(const OutputManifest & other) const
{
  if (Program != other.Program || Command != other.Command)
  {
    return false;
  }
  if (!SeriesInstanceUID.empty() || !other.SeriesInstanceUID.empty())
  {
    return SeriesInstanceUID == other.SeriesInstanceUID;
  }
  return Input == other.Input;
}

std::string
OutputManifest::Describe() const
{
  std::string text = Program + (Command.empty() ? "" : " " + Command);
  if (!SeriesInstanceUID.empty())
  {
    return text + " on series " + SeriesInstanceUID;
  }
  return Input.empty() ? text : text + " on " + Input;
}

std::string
CanonicalPath(const std::string & path)
{
  std::error_code error;
  const fs::path  given = path.empty() ? fs::path(".") : fs::path(path);
  fs::path        absolute = fs::absolute(given, error);
  if (error)
  {
    absolute = given;
  }
  fs::path canonical = fs::weakly_canonical(absolute, error);
  if (error)
  {
    canonical = absolute.lexically_normal();
  }
  std::string text = canonical.string();
  while (text.size() > 1 && text.back() == '/')
  {
    text.pop_back();
  }
  return text;
}

PathOverlap
ComparePaths(const std::string & output, const std::string & input)
{
  const fs::path out(CanonicalPath(output));
  const fs::path in(CanonicalPath(input));
  if (out == in || Equivalent(out, in))
  {
    return PathOverlap::Same;
  }
  if (IsAncestor(in, out))
  {
    return PathOverlap::Inside;
  }
  if (IsAncestor(out, in))
  {
    return PathOverlap::Contains;
  }
  // The same folders under other names (bind mounts, hard links): compare the ancestors that exist.
  for (fs::path a = out.parent_path(); !a.empty(); a = a.parent_path())
  {
    if (Equivalent(a, in))
    {
      return PathOverlap::Inside;
    }
    if (a == a.parent_path())
    {
      break;
    }
  }
  for (fs::path a = in.parent_path(); !a.empty(); a = a.parent_path())
  {
    if (Equivalent(a, out))
    {
      return PathOverlap::Contains;
    }
    if (a == a.parent_path())
    {
      break;
    }
  }
  return PathOverlap::Apart;
}

bool
ParseTemporaryName(const std::string & name, const std::string & targetName, long & pid)
{
  if (targetName.empty() || targetName.find('/') != std::string::npos)
  {
    return false;
  }
  const std::string prefix = "." + targetName + ".tmp.";
  if (name.compare(0, prefix.size(), prefix) != 0)
  {
    return false;
  }
  std::size_t at = prefix.size();
  std::size_t digits = 0;
  while (at + digits < name.size() && std::isdigit(static_cast<unsigned char>(name[at + digits])))
  {
    ++digits;
  }
  if (digits == 0 || digits > 10 || name[at] == '0')
  {
    return false;
  }
  const long long value = std::stoll(name.substr(at, digits));
  if (value > INT_MAX)
  {
    return false;
  }
  const std::string suffix = name.substr(at + digits);
  bool              known = suffix.empty() || suffix == ".old" || suffix == ".removing";
  if (!known && suffix.size() >= 2 && suffix.size() <= 21 && suffix[0] == '.')
  {
    known = suffix.find_first_not_of("0123456789", 1) == std::string::npos;
  }
  if (!known)
  {
    return false;
  }
  pid = static_cast<long>(value);
  return true;
}

bool
ProcessIsAlive(long pid)
{
  if (pid <= 0 || pid > INT_MAX)
  {
    return false;
  }
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH;
}

std::vector<std::string>
RemoveStaleTemporaries(const std::string & target, std::ostream * log, const std::string & logPrefix)
{
  std::vector<std::string> removed;
  std::string              path = target;
  while (path.size() > 1 && path.back() == '/')
  {
    path.pop_back();
  }
  const fs::path    p(path);
  const std::string name = p.filename().string();
  const fs::path    folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (name.empty() || name == "." || name == "..")
  {
    return removed;
  }
  std::error_code          error;
  std::vector<std::string> names;
  for (const auto & entry : fs::directory_iterator(folder, error))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  for (const auto & entry : names)
  {
    long pid = 0;
    if (!ParseTemporaryName(entry, name, pid) || pid == static_cast<long>(::getpid()) || ProcessIsAlive(pid))
    {
      continue;
    }
    const fs::path stale = p.has_parent_path() ? folder / entry : fs::path(entry);
    fs::remove_all(stale, error);
    if (error)
    {
      continue;
    }
    removed.push_back(entry);
    if (log)
    {
      *log << logPrefix << "removed " << stale.string() << ", left by process " << pid << " (no longer running)"
           << std::endl;
    }
  }
  return removed;
}

OutputFolderContents
InspectOutputFolder(const std::string & folder)
{
  OutputFolderContents contents;
  const fs::path       root(folder);
  std::error_code      error;
  if (!fs::is_directory(root, error))
  {
    contents.Exists = fs::exists(root, error);
    return contents;
  }
  contents.Exists = true;
  const fs::path manifestFile = root / OutputManifestFileName;
  if (Exists(manifestFile))
  {
    try
    {
      if (!fs::is_regular_file(fs::symlink_status(manifestFile, error)))
      {
        itkGenericExceptionMacro(<< manifestFile.string() << ": not a regular file");
      }
      contents.Manifest = OutputManifest::FromJson(ReadSmallFile(manifestFile), manifestFile.string());
      contents.HasManifest = true;
    }
    catch (const ExceptionObject & e)
    {
      contents.ManifestProblem = e.GetDescription();
    }
  }
  const std::set<std::string> listed(contents.Manifest.Entries.begin(), contents.Manifest.Entries.end());
  std::vector<std::string>    present;
  // Walk, but not into folders the manifest does not list: they are foreign as a whole.
  std::vector<std::string> pending{ "" };
  while (!pending.empty())
  {
    const std::string relative = pending.back();
    pending.pop_back();
    std::vector<std::string> names;
    for (const auto & entry : fs::directory_iterator(root / relative, error))
    {
      names.push_back(entry.path().filename().string());
    }
    if (error)
    {
      // A folder that cannot be read cannot be shown to hold only the program's files.
      contents.Foreign.push_back(relative.empty() ? std::string("./") : relative);
      error.clear();
      continue;
    }
    for (const auto & name : names)
    {
      std::string entry = relative + name;
      if (relative.empty() && name == OutputManifestFileName)
      {
        (contents.HasManifest ? contents.Own : contents.Foreign).push_back(entry);
        continue;
      }
      const bool isFolder = IsRealDirectory(root / entry);
      if (isFolder)
      {
        entry += "/";
      }
      if (contents.HasManifest && listed.count(entry))
      {
        contents.Own.push_back(entry);
        if (isFolder)
        {
          pending.push_back(entry);
        }
      }
      else
      {
        contents.Foreign.push_back(entry);
      }
    }
  }
  std::sort(contents.Own.begin(), contents.Own.end());
  std::sort(contents.Foreign.begin(), contents.Foreign.end());
  return contents;
}

void
CheckOutputFolder(const std::string & folder, const OutputFolderOptions & options)
{
  const fs::path  canonical(CanonicalPath(folder));
  const fs::path  parent = canonical.parent_path();
  std::error_code error;
  if (canonical == canonical.root_path())
  {
    itkGenericExceptionMacro(<< folder << ": a result folder cannot be the root folder");
  }
  if (!fs::is_directory(parent, error))
  {
    const fs::path given(folder);
    itkGenericExceptionMacro(<< folder << ": the parent folder "
                             << (given.has_parent_path() ? given.parent_path().string() : parent.string())
                             << " does not exist");
  }
  if (!fs::exists(canonical, error))
  {
    return;
  }
  if (!fs::is_directory(canonical, error))
  {
    itkGenericExceptionMacro(<< folder << ": cannot create the output folder: a file of that name exists");
  }
  struct stat self
  {};
  struct stat above
  {};
  if (::stat(canonical.c_str(), &self) == 0 && ::stat(parent.c_str(), &above) == 0 && self.st_dev != above.st_dev)
  {
    itkGenericExceptionMacro(<< folder << ": is a mount point; write the result into a folder inside it");
  }
  OutputFolderContents contents = InspectOutputFolder(canonical.string());
  if (!options.WriteManifest)
  {
    // No manifest: nothing present can be shown to be the program's.
    contents.Foreign.insert(contents.Foreign.end(), contents.Own.begin(), contents.Own.end());
    if (!contents.Foreign.empty() && !options.Force)
    {
      itkGenericExceptionMacro(<< folder << ": exists and is not empty (" << NameList(contents.Foreign)
                               << "); nothing in it is ever replaced");
    }
    return;
  }
  if (!contents.Foreign.empty() && !options.Force)
  {
    itkGenericExceptionMacro(<< folder << ": holds " << contents.Foreign.size()
                             << (contents.Foreign.size() == 1 ? " entry" : " entries") << " polyp-cad did not write ("
                             << NameList(contents.Foreign)
                             << "); not written (--force writes the result beside them and keeps them)");
  }
  if (contents.HasManifest && !options.Record.Command.empty() && !contents.Manifest.SameInputAs(options.Record) &&
      !options.Force)
  {
    itkGenericExceptionMacro(<< folder << ": holds the result of " << contents.Manifest.Describe() << ", not of "
                             << options.Record.Describe()
                             << "; not replaced (--force replaces that result, keeping any other files)");
  }
}

void
CheckOutputFile(const std::string & file, bool force)
{
  if (file.empty())
  {
    itkGenericExceptionMacro(<< "an output file needs a name");
  }
  const fs::path  p(file);
  std::error_code error;
  const fs::path  folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (fs::is_directory(p, error))
  {
    itkGenericExceptionMacro(<< file << ": is a folder; an output file name is needed");
  }
  if (!fs::is_directory(folder, error))
  {
    itkGenericExceptionMacro(<< file << ": cannot write (the folder " << folder.string() << " does not exist)");
  }
  if (Exists(p) && !force)
  {
    itkGenericExceptionMacro(<< file << ": exists; not replaced (--force replaces it)");
  }
}

void
CommitOutputFolder(const std::string &         temporary,
                   const std::string &         target,
                   const std::string &         name,
                   const OutputFolderOptions & options)
{
  const fs::path temp(temporary);
  const fs::path dest(target);
  FolderLock     lock(dest.parent_path());

  std::vector<std::string> written;
  ListEntries(temp, "", written);
  written.erase(std::remove(written.begin(), written.end(), std::string(OutputManifestFileName)), written.end());
  OutputManifest record = options.Record;
  record.Entries = written;
  record.Complete = true;
  if (options.WriteManifest)
  {
    WriteWholeFile(temp / OutputManifestFileName, record.ToJson());
  }

  // An absent target takes the new folder whole, in one rename.  An existing folder, even an empty one, is
  // kept (its permissions, its owner, a shell inside it): the result is moved into it.
  if (!Exists(dest))
  {
    const int code = RenameNoReplace(temp, dest);
    if (code == 0)
    {
      return;
    }
    if (code != EEXIST && code != ENOTEMPTY)
    {
      itkGenericExceptionMacro(<< name << ": cannot move the result into place (" << std::strerror(code) << ")");
    }
    // It has appeared meanwhile: merge as below.
  }

  // An existing folder: the checks again (it may have changed since the run started), then a merge that
  // replaces only the entries its manifest lists.
  CheckOutputFolder(name, options);
  OutputFolderContents contents = InspectOutputFolder(dest.string());
  if (!options.WriteManifest)
  {
    contents.Own.clear();
  }
  const std::set<std::string> own(contents.Own.begin(), contents.Own.end());
  const std::set<std::string> fresh(written.begin(), written.end());
  std::vector<std::string>    incoming = written;
  if (options.WriteManifest)
  {
    incoming.push_back(OutputManifestFileName);
  }
  for (const auto & entry : incoming)
  {
    const fs::path at = dest / Strip(entry);
    if (!Exists(at))
    {
      continue;
    }
    const bool folderThere = IsRealDirectory(at);
    const bool folderHere = entry.back() == '/';
    if (folderThere && folderHere)
    {
      continue; // merged into
    }
    if (!folderThere && own.count(Strip(entry)))
    {
      continue; // the program's own file: replaced
    }
    itkGenericExceptionMacro(<< name << ": " << Strip(entry)
                             << " is in the way (polyp-cad did not write it, so it does not replace it); "
                                "the folder is left as it was");
  }

  const std::string trashName = "." + dest.filename().string() + ".tmp." + std::to_string(::getpid()) + ".old";
  const fs::path    trash = dest.parent_path() / trashName;
  std::error_code   error;
  fs::remove_all(trash, error);
  if (!fs::create_directory(trash, error))
  {
    itkGenericExceptionMacro(<< name << ": cannot create a folder beside it (" << error.message() << ")");
  }
  MoveJournal journal(name);
  try
  {
    const fs::path manifestFile = dest / OutputManifestFileName;
    if (options.WriteManifest)
    {
      // While files move, the manifest lists the old and the new ones: a process killed now leaves a
      // folder whose every file of the program's is still known as such.
      OutputManifest        interim = record;
      std::set<std::string> both(fresh);
      for (const auto & entry : contents.Own)
      {
        if (entry != OutputManifestFileName)
        {
          both.insert(entry);
        }
      }
      interim.Entries.assign(both.begin(), both.end());
      interim.Complete = false;
      WriteWholeFile(trash / "interim", interim.ToJson());
      if (Exists(manifestFile))
      {
        journal.Move(manifestFile, trash / OutputManifestFileName, OutputManifestFileName);
      }
      journal.Move(trash / "interim", manifestFile, OutputManifestFileName);
    }
    // The program's old files out (into the folder that is removed at the end).
    for (const auto & entry : contents.Own)
    {
      if (entry.back() == '/' || entry == OutputManifestFileName)
      {
        continue;
      }
      const fs::path to = trash / entry;
      fs::create_directories(to.parent_path(), error);
      journal.Move(dest / entry, to, entry);
    }
    // The new ones in.
    MoveEntriesIn(temp, dest, "", journal);
    // The program's old folders that the new result has not: removed when nothing else is left in them.
    std::vector<std::string> folders;
    for (const auto & entry : contents.Own)
    {
      if (entry.back() == '/' && !fresh.count(entry))
      {
        folders.push_back(entry);
      }
    }
    std::sort(
      folders.begin(), folders.end(), [](const std::string & a, const std::string & b) { return a.size() > b.size(); });
    for (const auto & folder : folders)
    {
      journal.RemoveFolderIfEmpty(dest / Strip(folder));
    }
    if (options.WriteManifest && ::rename((temp / OutputManifestFileName).c_str(), manifestFile.c_str()) != 0)
    {
      const int code = errno;
      itkGenericExceptionMacro(<< name << ": cannot write " << OutputManifestFileName << " (" << std::strerror(code)
                               << "); the folder is left as it was");
    }
  }
  catch (...)
  {
    if (journal.Undo())
    {
      fs::remove_all(trash, error);
    } // else the old files that could not go back stay in the trash folder, beside the target
    throw;
  }
  fs::remove_all(trash, error);
  fs::remove_all(temp, error);
}

} // end namespace Output
} // end namespace LinesOfCurvature
} // end namespace itk

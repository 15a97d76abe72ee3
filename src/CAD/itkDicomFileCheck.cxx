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
#include "itkDicomFileCheck.h"
#include "itkMemoryBudget.h"
#include "itk_zlib.h"

#include <algorithm>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Dicom {

namespace {
constexpr std::uint32_t Undefined = 0xFFFFFFFFu;
constexpr int           MaximumDepth = 32;

/** Random access to the bytes of a file, or of a buffer in memory (an inflated data set). */
class Bytes
{
public:
  explicit Bytes(const std::string & fileName)
      : m_In(fileName, std::ios::binary)
  {
    if (m_In)
    {
      m_In.seekg(0, std::ios::end);
      const auto end = m_In.tellg();
      m_Size = end > 0 ? static_cast<std::uint64_t>(end) : 0;
    }
  }
  explicit Bytes(std::vector<unsigned char> data)
      : m_Data(std::move(data))
      , m_InMemory(true)
      , m_Size(m_Data.size())
  {}
  bool
  Good() const
  {
    return m_InMemory || static_cast<bool>(m_In);
  }
  std::uint64_t
  Size() const
  {
    return m_Size;
  }
  bool
  Read(std::uint64_t at, unsigned char * out, std::size_t n)
  {
    if (at > m_Size || n > m_Size - at)
    {
      return false;
    }
    if (m_InMemory)
    {
      std::copy_n(m_Data.begin() + static_cast<std::ptrdiff_t>(at), n, out);
      return true;
    }
    m_In.clear();
    m_In.seekg(static_cast<std::streamoff>(at));
    m_In.read(reinterpret_cast<char *>(out), static_cast<std::streamsize>(n));
    return static_cast<bool>(m_In);
  }

private:
  std::ifstream              m_In;
  std::vector<unsigned char> m_Data;
  bool                       m_InMemory{ false };
  std::uint64_t              m_Size{ 0 };
};

/** Inflates the raw deflate stream (RFC 1951, as the deflated transfer syntax stores the data set) of
 * `bytes` from `pos` on.  Refuses (false, `problem` set) a stream that does not inflate or that would
 * inflate to more than `limit` bytes (a deflate bomb). */
bool
InflateDataSet(Bytes &                      bytes,
               std::uint64_t                pos,
               std::uint64_t                limit,
               std::vector<unsigned char> & out,
               std::string &                problem)
{
  z_stream stream{};
  if (inflateInit2(&stream, -MAX_WBITS) != Z_OK)
  {
    problem = "the deflated data set cannot be inflated (zlib does not start)";
    return false;
  }
  std::vector<unsigned char> in(1 << 16), chunk(1 << 16);
  int                        status = Z_OK;
  bool                       ok = true;
  while (status != Z_STREAM_END && ok)
  {
    if (stream.avail_in == 0)
    {
      const std::uint64_t n = std::min<std::uint64_t>(in.size(), bytes.Size() - pos);
      if (n == 0)
      {
        problem = "the deflated data set is cut off";
        ok = false;
        break;
      }
      bytes.Read(pos, in.data(), static_cast<std::size_t>(n));
      pos += n;
      stream.next_in = in.data();
      stream.avail_in = static_cast<uInt>(n);
    }
    stream.next_out = chunk.data();
    stream.avail_out = static_cast<uInt>(chunk.size());
    status = inflate(&stream, Z_NO_FLUSH);
    if (status != Z_OK && status != Z_STREAM_END)
    {
      problem =
        std::string("the deflated data set does not inflate (") + (stream.msg ? stream.msg : "zlib error") + ")";
      ok = false;
      break;
    }
    const std::size_t produced = chunk.size() - stream.avail_out;
    if (out.size() + produced > limit)
    {
      problem =
        "the deflated data set inflates to more than " + std::to_string(limit >> 20) + " MB (the memory budget)";
      ok = false;
      break;
    }
    out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(produced));
  }
  inflateEnd(&stream);
  return ok;
}

/** A value representation of the standard (PS3.5 6.2); GDCM asserts on others in the meta group. */
bool
KnownVR(char a, char b)
{
  static const char * const known[] = { "AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD", "IS", "LO", "LT",
                                        "OB", "OD", "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ", "SS", "ST",
                                        "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV" };
  for (const char * vr : known)
  {
    if (vr[0] == a && vr[1] == b)
    {
      return true;
    }
  }
  return false;
}

/** A VR whose explicit-VR header has 2 reserved bytes and a 32-bit length (PS3.5 7.1.2). */
bool
HasLongLength(const std::string & vr)
{
  return vr == "OB" || vr == "OD" || vr == "OF" || vr == "OL" || vr == "OV" || vr == "OW" || vr == "SQ" || vr == "SV" ||
         vr == "UC" || vr == "UN" || vr == "UR" || vr == "UT" || vr == "UV";
}

std::string
TagName(std::uint16_t group, std::uint16_t element)
{
  char text[16];
  std::snprintf(text, sizeof(text), "(%04x,%04x)", group, element);
  return text;
}

/** A walk of data elements in one encoding. */
class Walker
{
public:
  Walker(Bytes & bytes, bool explicitVR, bool bigEndian)
      : m_Bytes(bytes)
      , m_Explicit(explicitVR)
      , m_Big(bigEndian)
  {}

  std::string Problem;

  std::uint16_t
  U16(const unsigned char * b) const
  {
    return static_cast<std::uint16_t>(m_Big ? (b[0] << 8) | b[1] : b[0] | (b[1] << 8));
  }
  std::uint32_t
  U32(const unsigned char * b) const
  {
    return m_Big ? (std::uint32_t{ b[0] } << 24) | (std::uint32_t{ b[1] } << 16) | (std::uint32_t{ b[2] } << 8) | b[3]
                 : b[0] | (std::uint32_t{ b[1] } << 8) | (std::uint32_t{ b[2] } << 16) | (std::uint32_t{ b[3] } << 24);
  }

  /** Elements from `pos` to `end`.  Inside an item of undefined length the walk ends at the item
   * delimiter; at the top level up to 7 trailing bytes are tolerated. */
  bool
  Elements(std::uint64_t & pos, std::uint64_t end, bool untilItemDelimiter, bool topLevel, int depth)
  {
    if (topLevel && pos >= end)
    {
      return Fail("no data elements");
    }
    while (pos < end)
    {
      unsigned char b[12];
      if (end - pos < 8 || !m_Bytes.Read(pos, b, 8))
      {
        // GDCM asserts (aborts) on a cut-off element header: such a file is refused.
        return Fail("an element header is cut off at byte " + std::to_string(pos));
      }
      const std::uint16_t group = U16(b), element = U16(b + 2);
      if (group == 0xFFFE)
      {
        if (element == 0xE00D && untilItemDelimiter)
        {
          pos += 8;
          return true;
        }
        return Fail("unexpected item tag " + TagName(group, element) + " at byte " + std::to_string(pos));
      }
      std::uint64_t length = 0, header = 8;
      bool          sequence = false, mayBeUndefined = true;
      if (m_Explicit)
      {
        const char v0 = static_cast<char>(b[4]), v1 = static_cast<char>(b[5]);
        if (!KnownVR(v0, v1))
        {
          return Fail("element " + TagName(group, element) + " has no valid VR");
        }
        const std::string vr{ v0, v1 };
        if (HasLongLength(vr))
        {
          if (end - pos < 12 || !m_Bytes.Read(pos, b, 12))
          {
            return Fail("the header of element " + TagName(group, element) + " is cut off");
          }
          length = U32(b + 8);
          header = 12;
          sequence = vr == "SQ";
          mayBeUndefined = vr == "SQ" || vr == "UN" || vr == "OB" || vr == "OW";
        }
        else
        {
          length = U16(b + 6);
          mayBeUndefined = false;
        }
      }
      else
      {
        length = U32(b + 4);
      }
      pos += header;
      if (length == Undefined && mayBeUndefined)
      {
        if (depth >= MaximumDepth)
        {
          return Fail("sequences nested deeper than " + std::to_string(MaximumDepth) + " levels");
        }
        const bool fragments = group == 0x7FE0 && element == 0x0010;
        if (!Items(pos, end, true, fragments, depth + 1))
        {
          return false;
        }
        continue;
      }
      if (length > end - pos)
      {
        return Fail("element " + TagName(group, element) + " declares " + std::to_string(length) + " bytes, only " +
                    std::to_string(end - pos) + " are left");
      }
      if (depth == 0)
      {
        Note(group, element, pos, length);
      }
      // A value of defined length that holds items is a sequence: its items must fit too.
      unsigned char first[4];
      if (!sequence && !m_Explicit && length >= 8 && m_Bytes.Read(pos, first, 4))
      {
        sequence = U16(first) == 0xFFFE && U16(first + 2) == 0xE000;
      }
      if (sequence)
      {
        if (depth >= MaximumDepth)
        {
          return Fail("sequences nested deeper than " + std::to_string(MaximumDepth) + " levels");
        }
        std::uint64_t inside = pos;
        if (!Items(inside, pos + length, false, false, depth + 1))
        {
          return false;
        }
      }
      pos += length;
    }
    return untilItemDelimiter ? Fail("an item of undefined length has no delimiter") : true;
  }

  /** The items of a sequence (or the fragments of encapsulated pixel data) from `pos`. */
  bool
  Items(std::uint64_t & pos, std::uint64_t end, bool undefinedLength, bool fragments, int depth)
  {
    while (true)
    {
      if (!undefinedLength && pos == end)
      {
        return true;
      }
      unsigned char b[8];
      if (end - pos < 8 || !m_Bytes.Read(pos, b, 8))
      {
        return Fail("a sequence is cut off at byte " + std::to_string(pos));
      }
      const std::uint16_t group = U16(b), element = U16(b + 2);
      const std::uint32_t length = U32(b + 4);
      pos += 8;
      if (group == 0xFFFE && element == 0xE0DD)
      {
        return true; // sequence delimiter
      }
      if (group != 0xFFFE || element != 0xE000)
      {
        return Fail("expected an item, found " + TagName(group, element));
      }
      if (length == Undefined)
      {
        if (fragments)
        {
          return Fail("a pixel data fragment of undefined length");
        }
        if (!Elements(pos, end, true, false, depth + 1))
        {
          return false;
        }
        continue;
      }
      if (length > end - pos)
      {
        return Fail("an item declares " + std::to_string(length) + " bytes, only " + std::to_string(end - pos) +
                    " are left");
      }
      if (!fragments)
      {
        std::uint64_t inside = pos;
        if (!Elements(inside, pos + length, false, false, depth + 1))
        {
          return false;
        }
      }
      pos += length;
    }
  }

  /** After a walk of the whole data set: native pixel data (of defined length) must hold the pixels the
   * header declares.  GDCM 3.0 copies Rows x Columns x samples x frames x BitsAllocated / 8 bytes out of
   * the value whatever its length (a heap over-read on a short value: found by fuzzing). */
  bool
  PixelDataHoldsTheImage()
  {
    if (m_PixelLength < 0 || m_Rows < 0 || m_Columns < 0 || m_Bits <= 0)
    {
      return true;
    }
    const std::uint64_t bits = static_cast<std::uint64_t>(m_Rows) * static_cast<std::uint64_t>(m_Columns) *
                               static_cast<std::uint64_t>(m_Samples) * static_cast<std::uint64_t>(m_Frames) *
                               static_cast<std::uint64_t>(m_Bits);
    const std::uint64_t needed = (bits + 7) / 8;
    if (static_cast<std::uint64_t>(m_PixelLength) < needed)
    {
      return Fail("the pixel data holds " + std::to_string(m_PixelLength) + " bytes; " + std::to_string(m_Columns) +
                  " x " + std::to_string(m_Rows) + " pixels x " + std::to_string(m_Samples) + " sample(s) x " +
                  std::to_string(m_Frames) + " frame(s) of " + std::to_string(m_Bits) + " bits need " +
                  std::to_string(needed));
    }
    return true;
  }

private:
  /** Keeps what PixelDataHoldsTheImage needs from a top-level element. */
  void
  Note(std::uint16_t group, std::uint16_t element, std::uint64_t pos, std::uint64_t length)
  {
    if (group == 0x7FE0 && element == 0x0010)
    {
      m_PixelLength = static_cast<std::int64_t>(length);
      return;
    }
    if (group != 0x0028)
    {
      return;
    }
    unsigned char b[16] = {};
    if (element == 0x0008)
    {
      // Number of Frames (IS): a decimal string.
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(length, 15));
      if (m_Bytes.Read(pos, b, n))
      {
        const long frames = std::strtol(reinterpret_cast<const char *>(b), nullptr, 10);
        m_Frames = frames > 1 ? frames : 1;
      }
      return;
    }
    if (length < 2 || !m_Bytes.Read(pos, b, 2))
    {
      return;
    }
    const std::int64_t value = U16(b);
    switch (element)
    {
      case 0x0002:
        m_Samples = value > 0 ? value : 1;
        break;
      case 0x0010:
        m_Rows = value;
        break;
      case 0x0011:
        m_Columns = value;
        break;
      case 0x0100:
        m_Bits = value;
        break;
      default:
        break;
    }
  }

  bool
  Fail(const std::string & problem)
  {
    Problem = problem;
    return false;
  }

  Bytes &      m_Bytes;
  bool         m_Explicit;
  bool         m_Big;
  std::int64_t m_Rows{ -1 }, m_Columns{ -1 }, m_Bits{ -1 }, m_Samples{ 1 }, m_Frames{ 1 }, m_PixelLength{ -1 };
};
} // namespace

std::string
TrimDicomValue(std::string value)
{
  while (!value.empty() && (value.back() == ' ' || value.back() == '\0'))
  {
    value.pop_back();
  }
  const auto first = value.find_first_not_of(' ');
  return first == std::string::npos ? std::string() : value.substr(first);
}

bool
DicomElementLengthsFit(const std::string & fileName, std::string & problem)
{
  Bytes bytes(fileName);
  if (!bytes.Good())
  {
    problem = "cannot be opened";
    return false;
  }
  const std::uint64_t size = bytes.Size();
  std::uint64_t       pos = 0;
  unsigned char       magic[4];
  if (size >= 132 && bytes.Read(128, magic, 4) && std::memcmp(magic, "DICM", 4) == 0)
  {
    pos = 132;
  }
  // The file meta group (0002,xxxx): explicit VR little endian.
  std::string transferSyntax;
  bool        haveMeta = false;
  {
    Walker meta(bytes, true, false);
    while (size - pos >= 8)
    {
      unsigned char b[12];
      bytes.Read(pos, b, 8);
      if (meta.U16(b) != 0x0002)
      {
        break;
      }
      haveMeta = true;
      const std::uint16_t element = meta.U16(b + 2);
      const std::string   vr{ static_cast<char>(b[4]), static_cast<char>(b[5]) };
      if (!KnownVR(vr[0], vr[1]))
      {
        problem = "meta element " + TagName(0x0002, element) + " has no valid VR";
        return false;
      }
      if (vr == "SQ")
      {
        // The file meta group holds no sequences; GDCM asserts on one (found by fuzzing).
        problem = "meta element " + TagName(0x0002, element) + " is a sequence (SQ)";
        return false;
      }
      std::uint64_t length = meta.U16(b + 6), header = 8;
      if (HasLongLength(vr))
      {
        if (size - pos < 12 || !bytes.Read(pos, b, 12))
        {
          problem = "the file meta group is cut off";
          return false;
        }
        length = meta.U32(b + 8);
        header = 12;
      }
      pos += header;
      if (length > size - pos)
      {
        problem = "meta element " + TagName(0x0002, element) + " declares " + std::to_string(length) + " bytes, only " +
                  std::to_string(size - pos) + " are left";
        return false;
      }
      if (element == 0x0010)
      {
        transferSyntax.resize(static_cast<std::size_t>(length));
        if (length > 0)
        {
          bytes.Read(pos, reinterpret_cast<unsigned char *>(&transferSyntax[0]), static_cast<std::size_t>(length));
        }
        while (!transferSyntax.empty() && (transferSyntax.back() == '\0' || transferSyntax.back() == ' '))
        {
          transferSyntax.pop_back();
        }
      }
      pos += length;
    }
  }
  if (transferSyntax == "1.2.840.10008.1.2.1.99")
  {
    // Deflated explicit VR little endian: the data set after the meta group is one deflate stream.
    std::vector<unsigned char> inflated;
    if (!InflateDataSet(bytes, pos, GetMemoryBudget(), inflated, problem))
    {
      return false;
    }
    Bytes         data(std::move(inflated));
    std::uint64_t at = 0;
    Walker        walker(data, true, false);
    if (walker.Elements(at, data.Size(), false, true, 0) && walker.PixelDataHoldsTheImage())
    {
      return true;
    }
    problem = "in the inflated data set: " + walker.Problem;
    return false;
  }
  bool explicitVR = true, bigEndian = false;
  if (haveMeta && !transferSyntax.empty())
  {
    explicitVR = transferSyntax != "1.2.840.10008.1.2";
    bigEndian = transferSyntax == "1.2.840.10008.1.2.2";
  }
  else if (size - pos >= 8)
  {
    // No transfer syntax: guess from the first element, as readers do.
    unsigned char b[8];
    bytes.Read(pos, b, 8);
    const unsigned little = b[0] | (b[1] << 8), big = (b[0] << 8) | b[1];
    bigEndian = little > 0x00FF && big <= 0x00FF;
    explicitVR = KnownVR(static_cast<char>(b[4]), static_cast<char>(b[5]));
  }
  const std::uint64_t start = pos;
  Walker              declared(bytes, explicitVR, bigEndian);
  if (declared.Elements(pos, size, false, true, 0))
  {
    if (declared.PixelDataHoldsTheImage())
    {
      return true;
    }
    problem = declared.Problem;
    return false;
  }
  if (explicitVR || bigEndian)
  {
    // GDCM retries an unreadable data set as implicit VR little endian: that reading must fit too.
    std::uint64_t again = start;
    Walker        implicit(bytes, false, false);
    if (implicit.Elements(again, size, false, true, 0))
    {
      if (implicit.PixelDataHoldsTheImage())
      {
        return true;
      }
      problem = implicit.Problem;
      return false;
    }
  }
  problem = declared.Problem;
  return false;
}

} // end namespace Dicom
} // end namespace LinesOfCurvature
} // end namespace itk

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
#include "itkLinesOfCurvatureJson.h"
#include "itkMacro.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {

JsonValue
JsonValue::MakeNumber(double v)
{
  JsonValue j;
  j.m_Type = Type::Number;
  j.m_Number = v;
  return j;
}
JsonValue
JsonValue::MakeString(std::string v)
{
  JsonValue j;
  j.m_Type = Type::String;
  j.m_String = std::move(v);
  return j;
}
JsonValue
JsonValue::MakeBoolean(bool v)
{
  JsonValue j;
  j.m_Type = Type::Boolean;
  j.m_Boolean = v;
  return j;
}
JsonValue
JsonValue::MakeArray()
{
  JsonValue j;
  j.m_Type = Type::Array;
  return j;
}
JsonValue
JsonValue::MakeObject()
{
  JsonValue j;
  j.m_Type = Type::Object;
  return j;
}

namespace {
const char *
TypeName(JsonValue::Type t)
{
  switch (t)
  {
    case JsonValue::Type::Null:
      return "null";
    case JsonValue::Type::Boolean:
      return "a boolean";
    case JsonValue::Type::Number:
      return "a number";
    case JsonValue::Type::String:
      return "a string";
    case JsonValue::Type::Array:
      return "an array";
    case JsonValue::Type::Object:
      return "an object";
  }
  return "unknown";
}
} // namespace

#define LOC_JSON_EXPECT(want, name)                                                                                    \
  if (m_Type != (want))                                                                                                \
  {                                                                                                                    \
    itkGenericExceptionMacro(<< context << ": expected " << name << ", found " << TypeName(m_Type));                   \
  }

double
JsonValue::AsNumber(const std::string & context) const
{
  LOC_JSON_EXPECT(Type::Number, "a number");
  return m_Number;
}
const std::string &
JsonValue::AsString(const std::string & context) const
{
  LOC_JSON_EXPECT(Type::String, "a string");
  return m_String;
}
bool
JsonValue::AsBoolean(const std::string & context) const
{
  LOC_JSON_EXPECT(Type::Boolean, "a boolean");
  return m_Boolean;
}
const std::vector<JsonValue> &
JsonValue::AsArray(const std::string & context) const
{
  LOC_JSON_EXPECT(Type::Array, "an array");
  return m_Array;
}
const std::vector<std::pair<std::string, JsonValue>> &
JsonValue::Members(const std::string & context) const
{
  LOC_JSON_EXPECT(Type::Object, "an object");
  return m_Object;
}
#undef LOC_JSON_EXPECT

bool
JsonValue::Has(const std::string & key) const
{
  if (m_Type != Type::Object)
  {
    return false;
  }
  for (const auto & m : m_Object)
  {
    if (m.first == key)
    {
      return true;
    }
  }
  return false;
}

const JsonValue &
JsonValue::Get(const std::string & key, const std::string & context) const
{
  for (const auto & m : Members(context))
  {
    if (m.first == key)
    {
      return m.second;
    }
  }
  itkGenericExceptionMacro(<< context << ": missing member '" << key << "'");
}

void
JsonValue::Append(JsonValue v)
{
  if (m_Type != Type::Array)
  {
    itkGenericExceptionMacro(<< "JsonValue::Append on " << TypeName(m_Type));
  }
  m_Array.push_back(std::move(v));
}

void
JsonValue::Set(const std::string & key, JsonValue v)
{
  if (m_Type != Type::Object)
  {
    itkGenericExceptionMacro(<< "JsonValue::Set on " << TypeName(m_Type));
  }
  for (auto & m : m_Object)
  {
    if (m.first == key)
    {
      m.second = std::move(v);
      return;
    }
  }
  m_Object.emplace_back(key, std::move(v));
}

namespace {
void
WriteString(std::ostringstream & out, const std::string & s)
{
  out << '"';
  for (unsigned char c : s)
  {
    switch (c)
    {
      case '"':
        out << "\\\"";
        break;
      case '\\':
        out << "\\\\";
        break;
      case '\n':
        out << "\\n";
        break;
      case '\t':
        out << "\\t";
        break;
      case '\r':
        out << "\\r";
        break;
      default:
        if (c < 0x20)
        {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
          out << buffer;
        }
        else
        {
          out << c;
        }
    }
  }
  out << '"';
}

void
WriteValue(std::ostringstream & out, const JsonValue & v, bool indent, int depth)
{
  const std::string pad = indent ? std::string(2 * (depth + 1), ' ') : std::string();
  const std::string closePad = indent ? std::string(2 * depth, ' ') : std::string();
  const char *      newline = indent ? "\n" : "";
  switch (v.GetType())
  {
    case JsonValue::Type::Null:
      out << "null";
      break;
    case JsonValue::Type::Boolean:
      out << (v.AsBoolean("") ? "true" : "false");
      break;
    case JsonValue::Type::Number: {
      const double x = v.AsNumber("");
      if (!std::isfinite(x))
      {
        out << "null";
      }
      else
      {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%.17g", x);
        // Prefer the shortest text that reads back to the same double.
        for (int digits = 6; digits < 17; ++digits)
        {
          char shorter[32];
          std::snprintf(shorter, sizeof(shorter), "%.*g", digits, x);
          if (std::strtod(shorter, nullptr) == x)
          {
            std::memcpy(buffer, shorter, sizeof(shorter));
            break;
          }
        }
        out << buffer;
      }
      break;
    }
    case JsonValue::Type::String:
      WriteString(out, v.AsString(""));
      break;
    case JsonValue::Type::Array: {
      const auto & a = v.AsArray("");
      if (a.empty())
      {
        out << "[]";
        break;
      }
      // Arrays of numbers stay on one line.
      bool flat = true;
      for (const auto & e : a)
      {
        flat = flat && (e.GetType() == JsonValue::Type::Number || e.GetType() == JsonValue::Type::Boolean);
      }
      out << '[';
      for (std::size_t i = 0; i < a.size(); ++i)
      {
        out << (i ? "," : "") << (flat ? (i ? " " : "") : newline) << (flat ? "" : pad);
        WriteValue(out, a[i], indent, depth + 1);
      }
      out << (flat ? "" : newline) << (flat ? "" : closePad) << ']';
      break;
    }
    case JsonValue::Type::Object: {
      const auto & m = v.Members("");
      if (m.empty())
      {
        out << "{}";
        break;
      }
      out << '{';
      for (std::size_t i = 0; i < m.size(); ++i)
      {
        out << (i ? "," : "") << newline << pad;
        WriteString(out, m[i].first);
        out << (indent ? ": " : ":");
        WriteValue(out, m[i].second, indent, depth + 1);
      }
      out << newline << closePad << '}';
      break;
    }
  }
}
} // namespace

std::string
JsonValue::Write(bool indent) const
{
  std::ostringstream out;
  WriteValue(out, *this, indent, 0);
  if (indent)
  {
    out << '\n';
  }
  return out.str();
}

/** Recursive-descent parser with positions for messages. */
class JsonParser
{
public:
  JsonParser(const std::string & text, const std::string & source)
      : m_Text(text)
      , m_Source(source)
  {}

  JsonValue
  ParseDocument()
  {
    if (m_Text.size() > (64u << 20))
    {
      Fail("larger than 64 MiB");
    }
    SkipSpace();
    JsonValue v = ParseValue(0);
    SkipSpace();
    if (m_Position != m_Text.size())
    {
      Fail("unexpected text after the value");
    }
    return v;
  }

private:
  [[noreturn]] void
  Fail(const std::string & what) const
  {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < m_Position && i < m_Text.size(); ++i)
    {
      if (m_Text[i] == '\n')
      {
        ++line;
        column = 1;
      }
      else
      {
        ++column;
      }
    }
    itkGenericExceptionMacro(<< m_Source << ":" << line << ":" << column << ": invalid JSON: " << what);
  }

  void
  SkipSpace()
  {
    while (m_Position < m_Text.size() && (m_Text[m_Position] == ' ' || m_Text[m_Position] == '\t' ||
                                          m_Text[m_Position] == '\n' || m_Text[m_Position] == '\r'))
    {
      ++m_Position;
    }
  }

  bool
  Consume(const char * word)
  {
    const std::size_t n = std::strlen(word);
    if (m_Text.compare(m_Position, n, word) == 0)
    {
      m_Position += n;
      return true;
    }
    return false;
  }

  JsonValue
  ParseValue(int depth)
  {
    if (depth > 64)
    {
      Fail("nested deeper than 64 levels");
    }
    if (m_Position >= m_Text.size())
    {
      Fail("unexpected end of text");
    }
    const char c = m_Text[m_Position];
    if (c == '{')
    {
      return ParseObject(depth);
    }
    if (c == '[')
    {
      return ParseArray(depth);
    }
    if (c == '"')
    {
      return JsonValue::MakeString(ParseString());
    }
    if (Consume("true"))
    {
      return JsonValue::MakeBoolean(true);
    }
    if (Consume("false"))
    {
      return JsonValue::MakeBoolean(false);
    }
    if (Consume("null"))
    {
      return JsonValue();
    }
    if (c == '-' || (c >= '0' && c <= '9'))
    {
      return ParseNumber();
    }
    Fail(std::string("unexpected character '") + c + "'");
  }

  JsonValue
  ParseNumber()
  {
    const std::size_t start = m_Position;
    if (m_Text[m_Position] == '-')
    {
      ++m_Position;
    }
    auto digits = [this]() {
      const std::size_t s = m_Position;
      while (m_Position < m_Text.size() && m_Text[m_Position] >= '0' && m_Text[m_Position] <= '9')
      {
        ++m_Position;
      }
      return m_Position - s;
    };
    if (m_Position < m_Text.size() && m_Text[m_Position] == '0')
    {
      ++m_Position;
    }
    else if (digits() == 0)
    {
      Fail("bad number");
    }
    if (m_Position < m_Text.size() && m_Text[m_Position] == '.')
    {
      ++m_Position;
      if (digits() == 0)
      {
        Fail("bad number: no digits after '.'");
      }
    }
    if (m_Position < m_Text.size() && (m_Text[m_Position] == 'e' || m_Text[m_Position] == 'E'))
    {
      ++m_Position;
      if (m_Position < m_Text.size() && (m_Text[m_Position] == '+' || m_Text[m_Position] == '-'))
      {
        ++m_Position;
      }
      if (digits() == 0)
      {
        Fail("bad number: no exponent digits");
      }
    }
    const std::string text = m_Text.substr(start, m_Position - start);
    errno = 0;
    const double v = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(v))
    {
      Fail("number out of range");
    }
    return JsonValue::MakeNumber(v);
  }

  std::string
  ParseString()
  {
    ++m_Position; // opening quote
    std::string out;
    while (true)
    {
      if (m_Position >= m_Text.size())
      {
        Fail("unterminated string");
      }
      const unsigned char c = static_cast<unsigned char>(m_Text[m_Position++]);
      if (c == '"')
      {
        return out;
      }
      if (c < 0x20)
      {
        Fail("control character in a string");
      }
      if (c != '\\')
      {
        out.push_back(static_cast<char>(c));
        continue;
      }
      if (m_Position >= m_Text.size())
      {
        Fail("unterminated escape");
      }
      const char e = m_Text[m_Position++];
      switch (e)
      {
        case '"':
        case '\\':
        case '/':
          out.push_back(e);
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'u': {
          unsigned long code = ParseHex4();
          if (code >= 0xD800 && code <= 0xDBFF)
          {
            if (!Consume("\\u"))
            {
              Fail("unpaired surrogate");
            }
            const unsigned long low = ParseHex4();
            if (low < 0xDC00 || low > 0xDFFF)
            {
              Fail("bad surrogate pair");
            }
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          }
          else if (code >= 0xDC00 && code <= 0xDFFF)
          {
            Fail("unpaired surrogate");
          }
          AppendUtf8(out, code);
          break;
        }
        default:
          Fail(std::string("bad escape '\\") + e + "'");
      }
    }
  }

  unsigned long
  ParseHex4()
  {
    if (m_Position + 4 > m_Text.size())
    {
      Fail("short \\u escape");
    }
    unsigned long v = 0;
    for (int i = 0; i < 4; ++i)
    {
      const char c = m_Text[m_Position++];
      v <<= 4;
      if (c >= '0' && c <= '9')
        v |= static_cast<unsigned long>(c - '0');
      else if (c >= 'a' && c <= 'f')
        v |= static_cast<unsigned long>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        v |= static_cast<unsigned long>(c - 'A' + 10);
      else
        Fail("bad hex digit in \\u escape");
    }
    return v;
  }

  static void
  AppendUtf8(std::string & out, unsigned long code)
  {
    if (code < 0x80)
    {
      out.push_back(static_cast<char>(code));
    }
    else if (code < 0x800)
    {
      out.push_back(static_cast<char>(0xC0 | (code >> 6)));
      out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
    }
    else if (code < 0x10000)
    {
      out.push_back(static_cast<char>(0xE0 | (code >> 12)));
      out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
    }
    else
    {
      out.push_back(static_cast<char>(0xF0 | (code >> 18)));
      out.push_back(static_cast<char>(0x80 | ((code >> 12) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
    }
  }

  JsonValue
  ParseArray(int depth)
  {
    ++m_Position;
    JsonValue a = JsonValue::MakeArray();
    SkipSpace();
    if (m_Position < m_Text.size() && m_Text[m_Position] == ']')
    {
      ++m_Position;
      return a;
    }
    while (true)
    {
      SkipSpace();
      a.m_Array.push_back(ParseValue(depth + 1));
      SkipSpace();
      if (m_Position >= m_Text.size())
      {
        Fail("unterminated array");
      }
      if (m_Text[m_Position] == ',')
      {
        ++m_Position;
        continue;
      }
      if (m_Text[m_Position] == ']')
      {
        ++m_Position;
        return a;
      }
      Fail("expected ',' or ']' in an array");
    }
  }

  JsonValue
  ParseObject(int depth)
  {
    ++m_Position;
    JsonValue o = JsonValue::MakeObject();
    SkipSpace();
    if (m_Position < m_Text.size() && m_Text[m_Position] == '}')
    {
      ++m_Position;
      return o;
    }
    while (true)
    {
      SkipSpace();
      if (m_Position >= m_Text.size() || m_Text[m_Position] != '"')
      {
        Fail("expected a member name in quotes");
      }
      std::string key = ParseString();
      SkipSpace();
      if (m_Position >= m_Text.size() || m_Text[m_Position] != ':')
      {
        Fail("expected ':' after a member name");
      }
      ++m_Position;
      SkipSpace();
      o.m_Object.emplace_back(std::move(key), ParseValue(depth + 1));
      SkipSpace();
      if (m_Position >= m_Text.size())
      {
        Fail("unterminated object");
      }
      if (m_Text[m_Position] == ',')
      {
        ++m_Position;
        continue;
      }
      if (m_Text[m_Position] == '}')
      {
        ++m_Position;
        return o;
      }
      Fail("expected ',' or '}' in an object");
    }
  }

  const std::string & m_Text;
  const std::string & m_Source;
  std::size_t         m_Position{ 0 };
};

JsonValue
ParseJson(const std::string & text, const std::string & sourceName)
{
  return JsonParser(text, sourceName).ParseDocument();
}

JsonValue
ReadJsonFile(const std::string & fileName)
{
  std::ifstream in(fileName, std::ios::binary);
  if (!in)
  {
    itkGenericExceptionMacro(<< fileName << ": cannot open (" << std::strerror(errno) << ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseJson(text.str(), fileName);
}

} // end namespace LinesOfCurvature
} // end namespace itk

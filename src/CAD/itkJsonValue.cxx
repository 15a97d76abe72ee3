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
#include "itkJsonValue.h"
#include "itkMacro.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace itk {
namespace LinesOfCurvature {
inline namespace Json {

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
      // Negative zero is written as 0: JSON readers (this one included) read "-0" as the integer 0, so writing
      // the sign would make a written file differ from the same file read and written again.
      const double x = v.AsNumber("") == 0.0 ? 0.0 : v.AsNumber("");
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

/** The reader: nlohmann/json's parser (strict RFC 8259, UTF-8 checked) driven through its SAX interface, which
 * builds the JsonValue directly (object members in file order, a repeated name kept twice: Get returns the
 * first) and adds the limits the module's files need: nesting depth <= 64, text <= 64 MiB, finite numbers. */
class JsonParser : public nlohmann::json_sax<nlohmann::json>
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
    if (!nlohmann::json::sax_parse(m_Text, this, nlohmann::json::input_format_t::json, true))
    {
      Fail(m_Error);
    }
    return std::move(m_Root);
  }

  bool
  null() override
  {
    return Add(JsonValue());
  }
  bool
  boolean(bool value) override
  {
    return Add(JsonValue::MakeBoolean(value));
  }
  bool
  number_integer(number_integer_t value) override
  {
    return Add(JsonValue::MakeNumber(static_cast<double>(value)));
  }
  bool
  number_unsigned(number_unsigned_t value) override
  {
    return Add(JsonValue::MakeNumber(static_cast<double>(value)));
  }
  bool
  number_float(number_float_t value, const string_t &) override
  {
    if (!std::isfinite(value))
    {
      return Stop("number out of range");
    }
    return Add(JsonValue::MakeNumber(value));
  }
  bool
  string(string_t & value) override
  {
    return Add(JsonValue::MakeString(std::move(value)));
  }
  bool
  binary(binary_t &) override
  {
    return Stop("binary values are not JSON text"); // only the binary formats have them
  }
  bool
  start_object(std::size_t) override
  {
    return Open(JsonValue::MakeObject());
  }
  bool
  key(string_t & name) override
  {
    m_Keys.back() = std::move(name);
    return true;
  }
  bool
  end_object() override
  {
    return Close();
  }
  bool
  start_array(std::size_t) override
  {
    return Open(JsonValue::MakeArray());
  }
  bool
  end_array() override
  {
    return Close();
  }
  bool
  parse_error(std::size_t position, const std::string &, const nlohmann::detail::exception & error) override
  {
    // nlohmann's text is "[json.exception.KIND.N] parse error at line L, column C: what" (or "[...] what"): keep
    // "what" and name the place by the parser's position (the character it stopped at).
    std::string text = error.what();
    if (text.compare(0, 16, "[json.exception.") == 0 && text.find("] ") != std::string::npos)
    {
      text.erase(0, text.find("] ") + 2);
    }
    if (text.compare(0, 11, "parse error") == 0 && text.find(": ") != std::string::npos)
    {
      text.erase(0, text.find(": ") + 2);
    }
    m_Error = text;
    m_Position = position > 0 ? position - 1 : 0;
    m_HasPosition = true;
    return false;
  }

private:
  /** Values are built bottom-up: each open container on m_Open (with the member name last read in m_Keys), added
   * to its parent when it closes. */
  bool
  Add(JsonValue value)
  {
    if (m_Open.size() > 64)
    {
      return Stop("nested deeper than 64 levels");
    }
    if (m_Open.empty())
    {
      m_Root = std::move(value);
    }
    else if (m_Open.back().IsArray())
    {
      m_Open.back().m_Array.push_back(std::move(value));
    }
    else
    {
      m_Open.back().m_Object.emplace_back(std::move(m_Keys.back()), std::move(value));
    }
    return true;
  }
  bool
  Open(JsonValue container)
  {
    if (m_Open.size() > 64)
    {
      return Stop("nested deeper than 64 levels");
    }
    m_Open.push_back(std::move(container));
    m_Keys.emplace_back();
    return true;
  }
  bool
  Close()
  {
    JsonValue done = std::move(m_Open.back());
    m_Open.pop_back();
    m_Keys.pop_back();
    return Add(std::move(done));
  }
  bool
  Stop(const std::string & what)
  {
    m_Error = what;
    return false;
  }

  [[noreturn]] void
  Fail(const std::string & what) const
  {
    if (!m_HasPosition)
    {
      itkGenericExceptionMacro(<< m_Source << ": invalid JSON: " << what);
    }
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

  const std::string &      m_Text;
  const std::string &      m_Source;
  JsonValue                m_Root;
  std::vector<JsonValue>   m_Open;
  std::vector<std::string> m_Keys;
  std::string              m_Error;
  std::size_t              m_Position{ 0 };
  bool                     m_HasPosition{ false };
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

} // end namespace Json
} // end namespace LinesOfCurvature
} // end namespace itk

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
#ifndef itkJsonValue_h
#define itkJsonValue_h

#include "LinesOfCurvatureCADExport.h"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace itk {
namespace LinesOfCurvature {
inline namespace Json {

/** \class JsonValue
 * \brief A parsed JSON value (RFC 8259): null, boolean, number, string, array or object.
 *
 * The module reads and writes small JSON files of its own (truth.json, marks.json, summary.json, the
 * scoring model).  ParseJson reads with nlohmann/json's strict parser and adds the module's bounds (nesting
 * depth <= 64, text <= 64 MiB, finite numbers); the accessors throw itk::ExceptionObject naming the file and
 * the member when a value is missing or of the wrong type.  Object members keep their order.  Write is the
 * module's own: its layout (arrays of numbers on one line, the shortest number text that reads back the same
 * double) is what every result file the module has written looks like. */
class LinesOfCurvatureCAD_EXPORT JsonValue
{
public:
  enum class Type
  {
    Null,
    Boolean,
    Number,
    String,
    Array,
    Object
  };

  JsonValue() = default;
  static JsonValue
  MakeNumber(double v);
  static JsonValue
  MakeString(std::string v);
  static JsonValue
  MakeBoolean(bool v);
  static JsonValue
  MakeArray();
  static JsonValue
  MakeObject();

  Type
  GetType() const
  {
    return m_Type;
  }
  bool
  IsNull() const
  {
    return m_Type == Type::Null;
  }
  bool
  IsObject() const
  {
    return m_Type == Type::Object;
  }
  bool
  IsArray() const
  {
    return m_Type == Type::Array;
  }

  /** Typed access; throws with `context` (e.g. "truth.json: polyps[2].diameter_mm") on a type mismatch. */
  double
  AsNumber(const std::string & context) const;
  const std::string &
  AsString(const std::string & context) const;
  bool
  AsBoolean(const std::string & context) const;
  const std::vector<JsonValue> &
  AsArray(const std::string & context) const;

  /** Object members. */
  bool
  Has(const std::string & key) const;
  /** The member; throws "<context>: missing member 'key'" when absent or when this is not an object. */
  const JsonValue &
  Get(const std::string & key, const std::string & context) const;
  const std::vector<std::pair<std::string, JsonValue>> &
  Members(const std::string & context) const;

  /** Building values. */
  void
  Append(JsonValue v);
  void
  Set(const std::string & key, JsonValue v);

  /** Compact or indented (2 spaces) JSON text; numbers with up to 17 significant digits, never NaN. */
  std::string
  Write(bool indent = true) const;

private:
  Type                                           m_Type{ Type::Null };
  bool                                           m_Boolean{ false };
  double                                         m_Number{ 0.0 };
  std::string                                    m_String;
  std::vector<JsonValue>                         m_Array;
  std::vector<std::pair<std::string, JsonValue>> m_Object;
  friend class JsonParser;
};

/** Parses JSON text; `sourceName` names it in messages ("file:line:column: ..."). */
LinesOfCurvatureCAD_EXPORT JsonValue
ParseJson(const std::string & text, const std::string & sourceName);

/** Reads and parses a JSON file. */
LinesOfCurvatureCAD_EXPORT JsonValue
ReadJsonFile(const std::string & fileName);

} // end namespace Json
} // end namespace LinesOfCurvature
} // end namespace itk

#endif

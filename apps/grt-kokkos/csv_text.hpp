#pragma once
// Numbers and strings as the program's CSV and record files write them.

#include <cstdio>
#include <string>

namespace grt {

/// `value` as %.17g, which reads back (strtod, Python's float, numpy) as the same double.
inline std::string exact(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

/// `text` as one CSV field: in double quotes, a quote inside doubled (RFC 4180), line breaks as
/// spaces, so that an error message with commas stays one field of one line.
inline std::string csv_quoted(const std::string& text) {
  std::string field = "\"";
  for (char c : text) {
    if (c == '"') field += '"';
    field += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return field + "\"";
}

}  // namespace grt

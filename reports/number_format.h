#pragma once
/// A number as the text and Markdown renderers print it: printf-formatted, infinity as
/// "unbounded" (an expected time with a way round a cycle that never ends).

#include <cmath>
#include <cstdio>
#include <string>

namespace lr {

inline std::string FormatNumber(double value, const char* format = "%.6g") {
  if (std::isinf(value)) return "unbounded";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace lr

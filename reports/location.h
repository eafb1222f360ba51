#pragma once
/// Where a span is, as every renderer prints it.

#include <string>

#include "frontend/source.h"

namespace lr {

struct Location {
  std::string path;
  LineCol start;
  LineCol end;
};

/// Path and 1-based start/end of `span`; an empty path for an invalid span.
Location Locate(const SourceManager& sources, Span span);
/// "path:line:col"
std::string FormatLocation(const SourceManager& sources, Span span);

}  // namespace lr

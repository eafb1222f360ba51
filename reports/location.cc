#include "reports/location.h"

namespace lr {

Location Locate(const SourceManager& sources, Span span) {
  if (!span.valid()) return {};
  const SourceFile& file = sources.file(span.file);
  return Location{file.path(), file.Locate(span.begin), file.Locate(span.end)};
}

std::string FormatLocation(const SourceManager& sources, Span span) {
  const Location location = Locate(sources, span);
  if (location.path.empty()) return {};
  return location.path + ":" + std::to_string(location.start.line) + ":" +
         std::to_string(location.start.column);
}

}  // namespace lr

#pragma once
/// Outcome statistics from execution logs (`--outcome-stats FILE`, docs/probability.md): CSV
/// lines `path,outcome,count`, the path naming an action instance from the analysed model down
/// (`CollectBlueObjects/look/drive/turn`). An optional header line `path,outcome,count` and
/// lines starting with `#` are skipped.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

struct OutcomeCount {
  std::string outcome;
  std::uint64_t count = 0;
  Span span;  // the line
};

struct OutcomeStats {
  std::map<std::string, std::vector<OutcomeCount>> by_path;
};

/// Reads a file already added to `sources`; malformed lines are LR504 findings.
OutcomeStats ParseOutcomeStats(const SourceManager& sources, FileId file, DiagnosticSink& sink);

}  // namespace lr

#pragma once
/// Human-readable findings, modelled on rustc and Clang:
///   path:line:col: error[LR404]: message
///      17 |   CloseGripper regrasp;
///         |   ^~~~~~~~~~~~~~~~~~~~
///   note: … (path:line:col)
///   help: …

#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

struct TextReportOptions {
  bool color = false;
};

std::string RenderText(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                       const TextReportOptions& options = {});
/// "2 errors, 1 warning" (or "no findings").
std::string SummaryLine(const std::vector<Diagnostic>& diagnostics);

}  // namespace lr

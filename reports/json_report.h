#pragma once
/// Findings as JSON (`--format json`); the schema is documented in docs/json-format.md.

#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

std::string RenderJson(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                       std::size_t files_checked);

}  // namespace lr

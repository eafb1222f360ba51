#pragma once
/// SARIF 2.1.0 for GitHub code scanning and other CI viewers: one run, a rule for every code,
/// notes as `relatedLocations`, witnesses as `codeFlows`, stable `partialFingerprints`.

#include <span>
#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

/// The long help of one rule (from `lightrocks explain`).
struct RuleHelp {
  std::string_view code;
  std::string_view markdown;
};

std::string RenderSarif(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                        std::span<const RuleHelp> help);

}  // namespace lr

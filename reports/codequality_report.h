#pragma once
/// GitLab's code-quality report (`--format codequality`, docs/ci.md): a JSON array with one
/// object per finding — `description`, `check_name` (the code), `fingerprint`, `severity`
/// (`info` for notes, `minor` for warnings, `critical` for errors) and `location` (`path`
/// relative to the working directory, `lines.begin`) — which GitLab shows in merge requests.

#include <string>
#include <vector>

#include "frontend/diagnostic.h"
#include "frontend/source.h"

namespace lr {

/// @param fingerprints  one per finding (a diff's); empty: reports/fingerprint.h's
std::string RenderCodeQuality(const std::vector<Diagnostic>& diagnostics,
                              const SourceManager& sources,
                              const std::vector<std::string>& fingerprints = {});

}  // namespace lr

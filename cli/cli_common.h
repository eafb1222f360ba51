#pragma once
/// Pieces the command-line front ends share.

#include <string>

#include "cli/commands.h"

namespace lr {

/// Applies `lightrocks.toml` (given or found upwards) to check options; false after a one-line
/// error on stderr.
bool ApplyConfig(const std::string& path, CheckOptions& check);
/// `text`, `json`, `sarif`, `junit`.
OutputFormat FormatNamed(const std::string& name);

}  // namespace lr

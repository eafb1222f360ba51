#include "cli/cli_common.h"

#include <iostream>

#include "cli/config.h"

namespace lr {

// Applies `lightrocks.toml` (given or found upwards) to check options; false after a one-line
// error on stderr.
bool ApplyConfig(const std::string& path, CheckOptions& check) {
  std::string error;
  const std::optional<Config> config = LoadConfig(path, error);
  if (!config) {
    std::cerr << "lightrocks: error: " << error << "\n";
    return false;
  }
  for (const std::string& root : config->roots) check.roots.push_back(root);
  check.exclude = config->exclude;
  check.severity = config->severity;
  return true;
}

OutputFormat FormatNamed(const std::string& name) {
  if (name == "json") return OutputFormat::kJson;
  if (name == "sarif") return OutputFormat::kSarif;
  if (name == "junit") return OutputFormat::kJunit;
  return OutputFormat::kText;
}

}  // namespace lr

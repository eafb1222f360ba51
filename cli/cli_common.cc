#include "cli/cli_common.h"

#include <iostream>

#include "cli/config.h"

namespace lr {

// Applies `lightrocks.toml` (given or found upwards) to check options; false after a one-line
// error on stderr.
bool ApplyConfig(const std::string& path, CheckOptions& check, Config* full) {
  std::string error;
  const std::optional<Config> config = LoadConfig(path, error);
  if (!config) {
    std::cerr << "lightrocks: error: " << error << "\n";
    return false;
  }
  for (const std::string& root : config->roots) check.roots.push_back(root);
  check.exclude = config->exclude;
  check.severity = config->severity;
  if (full != nullptr) *full = *config;
  return true;
}

void AddAnalyzeOptions(CLI::App& app, AnalyzeCommandOptions& analyze, std::string& format,
                       std::string& config) {
  app.add_option("paths", analyze.check.check.paths, "model files or folders (default: .)");
  app.add_option("-I,--include", analyze.check.check.roots, "model-path root (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--outcome-stats", analyze.outcome_stats,
                 "CSV `path,outcome,count` from execution logs (Laplace-smoothed likelihoods)");
  app.add_option("--failure-paths", analyze.failure_paths,
                 "how many of the most likely failure paths to list (default 3)");
  app.add_option("--format", format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit"}));
  app.add_option("-o,--output", analyze.check.output, "write the report to FILE");
  app.add_flag("--werror", analyze.check.werror, "warnings make the run fail (exit 1)");
  app.add_option("--config", config, "configuration file");
}

bool FinishAnalyzeOptions(AnalyzeCommandOptions& analyze, const std::string& format,
                          const std::string& config) {
  Config full;
  if (!ApplyConfig(config, analyze.check.check, &full)) return false;
  analyze.thresholds = full.thresholds;
  analyze.process_thresholds = full.process_thresholds;
  if (analyze.check.check.paths.empty()) analyze.check.check.paths.push_back(".");
  analyze.check.format = FormatNamed(format);
  return true;
}

OutputFormat FormatNamed(const std::string& name) {
  if (name == "json") return OutputFormat::kJson;
  if (name == "sarif") return OutputFormat::kSarif;
  if (name == "junit") return OutputFormat::kJunit;
  return OutputFormat::kText;
}

}  // namespace lr

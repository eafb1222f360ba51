#pragma once
/// Pieces the command-line front ends share.

#include <CLI/CLI.hpp>
#include <string>

#include "cli/commands.h"
#include "cli/config.h"

namespace lr {

/// Applies `lightrocks.toml` (given or found upwards) to check options; false after a one-line
/// error on stderr.
bool ApplyConfig(const std::string& path, CheckOptions& check, Config* full = nullptr);
/// The options of `lightrocks analyze` (shared by both executables; `--workcell` is added by
/// `lightrocks-verify`).
void AddAnalyzeOptions(CLI::App& app, AnalyzeCommandOptions& analyze, std::string& format,
                       std::string& config);
/// Applies the configuration (roots, severities, thresholds) and the format; false after an error.
bool FinishAnalyzeOptions(AnalyzeCommandOptions& analyze, const std::string& format,
                          const std::string& config);
/// `text`, `json`, `sarif`, `junit`.
OutputFormat FormatNamed(const std::string& name);

}  // namespace lr

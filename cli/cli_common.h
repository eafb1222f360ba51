#pragma once
/// Pieces the command-line front ends share.

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "cli/commands.h"
#include "pipeline/config.h"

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

/// `--color auto|always|never`, for every command that prints diagnostics (docs/decisions.md).
void AddColorOption(CLI::App& app, std::string& when);
/// Whether text written to the file descriptor `fd` is coloured: `always`, or `auto` on a
/// terminal (`fd` -1: a file, never a terminal).
bool UseColor(const std::string& when, int fd);

/// Writes a command-line error of `app` (parsing `argv` threw `error`) to `err` and returns 2:
/// the usage of a command given without its sub-command, "did you mean" for a command or a long
/// option that does not exist, CLI11's message otherwise.
int ReportUsageError(const CLI::App& app, int argc, const char* const* argv,
                     const CLI::ParseError& error, std::ostream& err);

}  // namespace lr

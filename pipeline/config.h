#pragma once
/// `lightrocks.toml`: found from the working directory upwards, or given with `--config`.
///
///   roots = ["models"]                      # model-path roots, relative to this file
///   exclude = ["models/examples/faulty/**"]  # files not checked when a folder is searched
///   [severity]
///   LR409 = "off"                            # "error", "warning", "note" or "off"
///   [thresholds]                             # gates of the probabilistic analysis
///   min_success_probability = 0.99
///   max_expected_cycle_time = "10 s"
///   success_outcomes = ["done"]
///   [thresholds.ScrewAssembly]               # per process, overriding the global values
///   min_success_probability = 0.95

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/diagnostic.h"

namespace lr {

struct Thresholds {
  std::optional<double> min_success_probability;
  std::optional<std::string> max_expected_cycle_time;  // a Duration literal, e.g. "10 s"
  std::optional<double> max_expected_cycle_seconds;     // the same in seconds
  std::vector<std::string> success_outcomes;
};

struct Config {
  std::string path;  // the file it was read from; empty: no configuration
  std::vector<std::string> roots;    // resolved against the file's folder
  std::vector<std::string> exclude;  // resolved against the file's folder
  std::map<Code, std::optional<Severity>> severity;  // nullopt: the code is off
  Thresholds thresholds;
  std::map<std::string, Thresholds> process_thresholds;
};

/// Reads `explicit_path`, or the nearest `lightrocks.toml` from the working directory upwards.
/// Returns nullopt and sets `error` (one line) when the file is unreadable or invalid.
std::optional<Config> LoadConfig(const std::string& explicit_path, std::string& error);

/// Reads the configuration `text` as the file at `path` (an editor's buffer, a fuzzer's input):
/// its paths resolve against that file's folder and `error` names it. Returns nullopt and sets
/// `error` (one line) when the text is invalid.
std::optional<Config> ParseConfig(const std::string& path, std::string_view text,
                                  std::string& error);

}  // namespace lr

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
///   [diff]                                   # gates of `lightrocks diff` (docs/ci.md)
///   max_success_probability_drop = 0.01      # absolute, in [0, 1]
///   max_cycle_time_growth = "5 %"            # relative: "5 %" or the fraction 0.05
///   max_cycle_time_increase = "2 s"          # absolute, a duration
///   [diff.ScrewAssembly]                     # per net, overriding the global values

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

/// `[diff]`: how much a change may worsen a net before `lightrocks diff` fails (exit 1).
struct DiffThresholds {
  std::optional<double> max_success_probability_drop;  // absolute, in [0, 1]
  std::optional<double> max_cycle_time_growth;         // relative: 0.05 is 5 %
  std::optional<double> max_cycle_time_increase;       // s
};

struct Config {
  std::string path;  // the file it was read from; empty: no configuration
  std::vector<std::string> roots;    // resolved against the file's folder
  std::vector<std::string> exclude;  // resolved against the file's folder
  std::map<Code, std::optional<Severity>> severity;  // nullopt: the code is off
  Thresholds thresholds;
  std::map<std::string, Thresholds> process_thresholds;
  DiffThresholds diff;
  std::map<std::string, DiffThresholds> net_diff;  // `[diff.NAME]`, by model name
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

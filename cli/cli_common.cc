#include "cli/cli_common.h"

#include <unistd.h>

#include <iostream>
#include <string_view>
#include <vector>

#include "pipeline/config.h"
#include "frontend/lexer.h"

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
  app.add_option("--failure-paths", analyze.goals.failure_paths,
                 "how many of the most likely failure paths to list (default 3)");
  app.add_option("--format", format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit"}));
  app.add_option("-o,--output", analyze.check.output, "write the report to FILE");
  app.add_flag("--werror", analyze.check.werror, "warnings make the run fail (exit 1)");
  app.add_option("--config", config, "configuration file");
  AddColorOption(app, analyze.color);
}

bool FinishAnalyzeOptions(AnalyzeCommandOptions& analyze, const std::string& format,
                          const std::string& config) {
  Config full;
  if (!ApplyConfig(config, analyze.check.check, &full)) return false;
  analyze.goals.thresholds = full.thresholds;
  analyze.goals.process_thresholds = full.process_thresholds;
  if (analyze.check.check.paths.empty()) analyze.check.check.paths.push_back(".");
  analyze.check.format = FormatNamed(format);
  analyze.check.color = analyze.check.format == OutputFormat::kText &&
                        UseColor(analyze.color, analyze.check.output.empty() ? STDOUT_FILENO : -1);
  return true;
}

OutputFormat FormatNamed(const std::string& name) {
  if (name == "json") return OutputFormat::kJson;
  if (name == "sarif") return OutputFormat::kSarif;
  if (name == "junit") return OutputFormat::kJunit;
  return OutputFormat::kText;
}

void AddColorOption(CLI::App& app, std::string& when) {
  app.add_option("--color", when, "colour the findings: auto (on a terminal), always or never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
}

bool UseColor(const std::string& when, int fd) {
  return when == "always" || (when == "auto" && isatty(fd) != 0);
}

namespace {

// The closest of `candidates` to `word`, as the resolver's suggestions: within a quarter of the
// word's length, at least 2 edits; empty when none is that close.
std::string Closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 4) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = EditDistance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

const CLI::App* SubcommandNamed(const CLI::App& app, std::string_view name) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(std::string(name))) return sub;
  }
  return nullptr;
}

std::string CommandPath(const CLI::App& app) {
  return app.get_parent() == nullptr ? app.get_name()
                                     : CommandPath(*app.get_parent()) + " " + app.get_name();
}

}  // namespace

int ReportUsageError(const CLI::App& app, int argc, const char* const* argv,
                     const CLI::ParseError& error, std::ostream& err) {
  // Walk the words as CLI11 does: sub-commands descend, `--name` must be an option of the
  // command reached so far. The first word that fits nothing is the one to explain.
  const CLI::App* command = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;
    if (arg.size() > 2 && arg.starts_with("--")) {
      const std::string name(arg.substr(0, arg.find('=')));
      if (command->get_option_no_throw(name) != nullptr) continue;
      std::vector<std::string> names;
      for (const CLI::Option* option : command->get_options()) {
        for (const std::string& long_name : option->get_lnames()) names.push_back("--" + long_name);
      }
      const std::string path = CommandPath(*command);
      // One line, as every usage error: the closest option, then where the list is.
      const std::string close = Closest(name, names);
      err << "lightrocks: error: `" << path << "` has no option `" << name << "`"
          << (close.empty() ? "" : "; did you mean `" + close + "`?") << " (`" << path
          << " --help` lists its options)\n";
      return 2;
    }
    if (arg.starts_with("-")) continue;
    if (const CLI::App* sub = SubcommandNamed(*command, arg)) {
      command = sub;
      continue;
    }
    // A word where a command has only sub-commands: a command that does not exist.
    const bool takes_words =
        !command->get_options([](const CLI::Option* o) { return o->get_positional(); }).empty();
    if (!takes_words && !command->get_subcommands([](const CLI::App*) { return true; }).empty()) {
      std::vector<std::string> names;
      for (const CLI::App* sub : command->get_subcommands([](const CLI::App*) { return true; })) {
        names.push_back(sub->get_name());
      }
      const std::string path = CommandPath(*command);
      const std::string close = Closest(arg, names);
      err << "lightrocks: error: `" << path << "` has no command `" << arg << "`"
          << (close.empty() ? "" : "; did you mean `" + close + "`?") << " (`" << path
          << " --help` lists the commands)\n";
      return 2;
    }
  }
  // A command that needs a sub-command, given without one: its usage and the list.
  if (command->get_require_subcommand_min() > 0) {
    err << (command->get_parent() == nullptr ? command->help()
                                             : command->help(CommandPath(*command->get_parent())));
    return 2;
  }
  err << "lightrocks: error: " << error.what() << " (see `" << CommandPath(*command)
      << " --help`)\n";
  return 2;
}

}  // namespace lr

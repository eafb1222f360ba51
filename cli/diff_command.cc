// `lightrocks diff BASE HEAD [PATH…]`: what a change does to a model library (pipeline/diff.h),
// rendered as text, Markdown, JSON, SARIF or GitLab code quality (reports/diff_report.h).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <fstream>
#include <iterator>
#include <ostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/explanations.h"
#include "reports/diff_report.h"

namespace lr {

void AddDiffOptions(CLI::App& app, DiffCommandOptions& options) {
  app.add_option("base", options.diff.base, "the version before: a folder or a git revision")
      ->required();
  app.add_option("head", options.diff.head, "the version after: a folder or a git revision")
      ->required();
  app.add_option("paths", options.diff.paths,
                 "model files or folders inside both versions (default: the configured roots, "
                 "else everything)");
  app.add_option("--workcell", options.diff.workcell,
                 "a workcell inside both versions: compare its taught poses and the motions of "
                 "the nets the change reaches");
  app.add_option("--format", options.format, "output format")
      ->check(CLI::IsMember({"text", "markdown", "json", "sarif", "codequality"}));
  app.add_option("-o,--output", options.output, "write the report to FILE");
  app.add_option("--also", options.also,
                 "also write the report in FORMAT to FILE (FORMAT=FILE, repeatable): one diff, "
                 "several reports")
      ->allow_extra_args(false);
  app.add_flag("--werror", options.diff.werror, "new warnings make the diff fail (exit 1)");
  app.add_option("--config", options.diff.config,
                 "configuration for both versions, its paths relative to each version's root "
                 "(default: each version's own lightrocks.toml)");
  app.add_option("--error-limit", options.diff.error_limit,
                 "errors per file before the rest are summarised");
  AddColorOption(app, options.color);
}

namespace {

constexpr std::string_view kFormats[] = {"text", "markdown", "json", "sarif", "codequality"};

std::string Render(const DiffResult& diff, std::string_view format, bool color) {
  if (format == "markdown") return RenderDiffMarkdown(diff);
  if (format == "json") return RenderDiffJson(diff);
  if (format == "sarif") {
    std::vector<RuleHelp> help;
    for (const Explanation& e : AllExplanations()) help.push_back({e.code, e.markdown});
    return RenderDiffSarif(diff, help);
  }
  if (format == "codequality") return RenderDiffCodeQuality(diff);
  return RenderDiffText(diff, {color});
}

}  // namespace

int RunDiffCommand(const DiffCommandOptions& options, std::ostream& out, std::ostream& err,
                   const DiffRunner& runner) {
  // `--also FORMAT=FILE`, read before the (long) diff runs.
  std::vector<std::pair<std::string, std::string>> also;
  for (const std::string& spec : options.also) {
    const std::size_t eq = spec.find('=');
    const std::string format = spec.substr(0, eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || eq + 1 == spec.size() ||
        std::find(std::begin(kFormats), std::end(kFormats), format) == std::end(kFormats)) {
      err << "lightrocks: error: `--also " << spec
          << "`: expected FORMAT=FILE with FORMAT one of text, markdown, json, sarif, "
             "codequality\n";
      return 2;
    }
    also.emplace_back(format, spec.substr(eq + 1));
  }
  // A diff reports bad input as its problem; anything thrown below it (a file system that fails
  // under it, memory) is one line and exit 2 as well, after the temporary trees are removed.
  DiffResult diff;
  try {
    diff = runner ? runner(options.diff) : RunDiff(options.diff);
  } catch (const std::exception& e) {
    err << "lightrocks: error: the diff stopped: " << e.what() << "\n";
    return 2;
  }
  if (!diff.ok()) {
    err << "lightrocks: error: " << diff.problem_message << "\n";
    return 2;
  }
  for (const auto& [format, path] : also) {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file << Render(diff, format, options.color == "always");
    if (!file) {
      err << "lightrocks: error: cannot write `" << path << "`\n";
      return 2;
    }
  }
  const bool color = UseColor(options.color, options.output.empty() ? STDOUT_FILENO : -1);
  const std::string report = Render(diff, options.format, color);
  if (options.output.empty()) {
    out << report;
  } else {
    std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
    file << report;
    if (!file) {
      err << "lightrocks: error: cannot write `" << options.output << "`\n";
      return 2;
    }
    if (options.format != "text") {
      out << "diff " << DiffVerdictLine(diff) << " (report in " << options.output << ")\n";
    }
  }
  return diff.failed() ? 1 : 0;
}

}  // namespace lr

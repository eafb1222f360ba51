// `lightrocks`: the command line. Parses arguments and hands over to the sub-commands.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/config.h"

namespace {

// Applies `lightrocks.toml` (given or found upwards) to check options; false after a one-line
// error on stderr.
bool ApplyConfig(const std::string& path, lr::CheckOptions& check) {
  std::string error;
  const std::optional<lr::Config> config = lr::LoadConfig(path, error);
  if (!config) {
    std::cerr << "lightrocks: error: " << error << "\n";
    return false;
  }
  for (const std::string& root : config->roots) check.roots.push_back(root);
  check.exclude = config->exclude;
  check.severity = config->severity;
  return true;
}

lr::OutputFormat FormatNamed(const std::string& name) {
  if (name == "json") return lr::OutputFormat::kJson;
  if (name == "sarif") return lr::OutputFormat::kSarif;
  if (name == "junit") return lr::OutputFormat::kJunit;
  return lr::OutputFormat::kText;
}

constexpr const char* kDescription =
    "lightrocks — checks LightRocks robot assembly models (processes, tasks, skills, actions,\n"
    "class diagrams, workcells) before they reach a robot.\n\n"
    "Exit codes: 0 no errors, 1 errors found, 2 usage or I/O error.";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "lightrocks"};
  app.set_version_flag("--version", std::string("lightrocks ") + LR_VERSION);
  app.require_subcommand(1);

  lr::CheckCommandOptions check;
  std::string check_format = "text";
  std::string color = "auto";
  CLI::App* check_cmd = app.add_subcommand("check", "parse, resolve and check models");
  check_cmd->add_option("paths", check.check.paths, "model files or folders (default: .)");
  check_cmd->add_option("-I,--include", check.check.roots,
                        "model-path root (repeatable; default: the given folders)");
  check_cmd->add_option("--format", check_format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit"}));
  check_cmd->add_option("-o,--output", check.output, "write the report to FILE");
  check_cmd->add_flag("--werror", check.werror, "warnings make the run fail (exit 1)");
  check_cmd->add_option("--baseline", check.baseline,
                        "report only findings whose fingerprint is not in FILE");
  check_cmd->add_option("--write-baseline", check.write_baseline,
                        "record the fingerprints of the current findings in FILE");
  std::string config_path;
  check_cmd->add_option("--config", config_path,
                        "configuration file (default: lightrocks.toml here or above)");
  check_cmd->add_option("--workcell", check.check.workcell,
                        "workcell whose taught poses `@name` must exist (LR109)");
  check_cmd->add_option("--error-limit", check.check.error_limit,
                        "errors shown per file before the rest are summarised");
  check_cmd->add_option("--color", color, "colour the text output")
      ->check(CLI::IsMember({"auto", "always", "never"}));

  lr::FmtCommandOptions fmt;
  CLI::App* fmt_cmd = app.add_subcommand("fmt", "print models in the canonical layout");
  fmt_cmd->add_option("paths", fmt.paths, "model files or folders")->required();
  fmt_cmd->add_flag("--check", fmt.check, "list files not in canonical layout (exit 1); write nothing");
  fmt_cmd->add_flag("--write", fmt.write, "rewrite files in place");

  lr::VerifyCommandOptions verify;
  std::string verify_format = "text";
  std::string verify_config;
  CLI::App* verify_cmd = app.add_subcommand(
      "verify", "check taught poses and motions in a workcell (IK, collisions, motion planning)");
  verify_cmd->add_option("paths", verify.check.check.paths, "model files or folders");
  verify_cmd->add_option("--workcell", verify.check.check.workcell, "the workcell")->required();
  verify_cmd->add_option("-I,--include", verify.check.check.roots, "model-path root (repeatable)");
  verify_cmd->add_option("--format", verify_format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit"}));
  verify_cmd->add_option("-o,--output", verify.check.output, "write the report to FILE");
  verify_cmd->add_flag("--werror", verify.check.werror, "warnings make the run fail (exit 1)");
  verify_cmd->add_option("--min-clearance-mm", verify.min_clearance,
                         "minimum clearance in mm (LR607; default 10)")
      ->transform([](std::string value) { return std::to_string(std::stod(value) / 1000); });
  verify_cmd->add_option("--joint-margin-deg", verify.joint_limit_margin_deg,
                         "joint-limit margin in degrees (LR608; default 5)");
  verify_cmd->add_option("--resolution-mm", verify.resolution,
                         "largest robot motion between collision checks in mm (default 2)")
      ->transform([](std::string value) { return std::to_string(std::stod(value) / 1000); });
  verify_cmd->add_option("--plan-budget", verify.plan_budget,
                         "seconds of motion planning per colliding motion (default 1)");
  verify_cmd->add_option("--package", verify.packages,
                         "resolve package://NAME/… meshes in DIR (NAME=DIR, repeatable)");
  verify_cmd->add_option("--config", verify_config, "configuration file");

  lr::StatechartCommandOptions statechart;
  CLI::App* statechart_cmd =
      app.add_subcommand("statechart", "print the hierarchical statechart of a skill, task or process");
  statechart_cmd->add_option("model", statechart.model, "model file or qualified name")->required();
  statechart_cmd->add_option("-I,--include", statechart.roots, "model-path root (repeatable)");
  statechart_cmd->add_option("--format", statechart.format, "output format")
      ->check(CLI::IsMember({"json", "dot"}));

  std::string code;
  bool all = false;
  CLI::App* explain_cmd = app.add_subcommand("explain", "explain a diagnostic code");
  explain_cmd->add_option("code", code, "a code such as LR404");
  explain_cmd->add_flag("--all", all, "every explanation as one Markdown document");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "lightrocks: error: " << e.what() << " (see `lightrocks --help`)\n";
    return 2;
  }

  if (check_cmd->parsed()) {
    if (!ApplyConfig(config_path, check.check)) return 2;
    if (check.check.paths.empty()) check.check.paths.push_back(".");
    check.format = FormatNamed(check_format);
    check.color = color == "always" || (color == "auto" && isatty(STDOUT_FILENO) != 0 &&
                                        check.format == lr::OutputFormat::kText);
    return lr::RunCheckCommand(check, std::cout, std::cerr);
  }
  if (fmt_cmd->parsed()) {
    if (fmt.check && fmt.write) {
      std::cerr << "lightrocks: error: `--check` and `--write` exclude each other\n";
      return 2;
    }
    return lr::RunFmtCommand(fmt, std::cout, std::cerr);
  }
  if (verify_cmd->parsed()) {
    if (!ApplyConfig(verify_config, verify.check.check)) return 2;
    if (verify.check.check.paths.empty()) verify.check.check.paths.push_back(".");
    verify.check.format = FormatNamed(verify_format);
    return lr::RunVerifyCommand(verify, std::cout, std::cerr);
  }
  if (statechart_cmd->parsed()) {
    lr::CheckOptions from_config;
    if (!ApplyConfig("", from_config)) return 2;
    for (const std::string& root : from_config.roots) statechart.roots.push_back(root);
    return lr::RunStatechartCommand(statechart, std::cout, std::cerr);
  }
  if (explain_cmd->parsed()) {
    if (code.empty() && !all) {
      std::cerr << "lightrocks: error: `explain` needs a code such as LR404, or `--all`\n";
      return 2;
    }
    return lr::RunExplainCommand(code, all, std::cout, std::cerr);
  }
  return 2;
}

// `lightrocks`: the command line. Parses arguments and hands over to the sub-commands.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"

namespace {

constexpr const char* kDescription =
    "lightrocks — checks LightRocks robot assembly models (processes, tasks, skills, actions,\n"
    "class diagrams, workcells) before they reach a robot.\n\n"
    "Exit codes: 0 no errors, 1 errors found, 2 usage or I/O error.";

// Replaces this process by `lightrocks-verify` beside this executable (for `verify`,
// `simulate`, `report`, `robot` and `analyze --workcell`); returns only on failure. A
// `lightrocks` copied without its sibling says which file it looked for, and where.
int ExecVerify(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path folder = ec ? fs::path(argv[0]).parent_path() : self.parent_path();
  const std::string verify = (folder / "lightrocks-verify").string();
  if (access(verify.c_str(), X_OK) != 0) {
    const int error = errno;
    std::cerr << "lightrocks: error: `" << argv[1] << "` is run by `lightrocks-verify`, which "
              << (error == ENOENT ? "is not" : "cannot be run") << " beside this executable: "
              << verify << (error == ENOENT ? "" : std::string(" (") + std::strerror(error) + ")")
              << "\n"
              << "help: install both executables into one folder, as `cmake --install BUILD "
                 "--prefix PREFIX` does (PREFIX/bin)\n";
    return 2;
  }
  std::vector<char*> args{const_cast<char*>(verify.c_str())};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(verify.c_str(), args.data());
  std::cerr << "lightrocks: error: cannot run `" << verify << "`: " << std::strerror(errno) << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string_view(argv[1]) == "verify" || std::string_view(argv[1]) == "simulate" ||
                   std::string_view(argv[1]) == "report" || std::string_view(argv[1]) == "robot" ||
                   std::string_view(argv[1]) == "lsp")) {
    return ExecVerify(argc, argv);
  }
  // `analyze --workcell` takes its durations from the simulation, and `diff --workcell`
  // verifies the poses and motions the change reaches: both in the kinematic executable.
  if (argc > 1 &&
      (std::string_view(argv[1]) == "analyze" || std::string_view(argv[1]) == "diff")) {
    for (int i = 2; i < argc; ++i) {
      const std::string_view arg = argv[i];
      if (arg == "--workcell" || arg.rfind("--workcell=", 0) == 0) return ExecVerify(argc, argv);
    }
  }
  CLI::App app{kDescription, "lightrocks"};
  app.set_version_flag("--version", std::string("lightrocks ") + LR_VERSION);
  app.require_subcommand(1);

  lr::CheckCommandOptions check;
  std::string check_format = "text";
  std::string color = "auto";
  CLI::App* check_cmd = app.add_subcommand("check", "parse, resolve and check models");
  check_cmd->add_option("paths", check.check.paths, "model files or folders (default: .)");
  check_cmd->add_option("-I,--include", check.check.roots,
                        "model-path root (repeatable; default: the given folders)")
      ->allow_extra_args(false);
  check_cmd->add_option("--format", check_format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit", "codequality"}));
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
  lr::AddColorOption(*check_cmd, color);

  lr::FmtCommandOptions fmt;
  CLI::App* fmt_cmd = app.add_subcommand("fmt", "print models in the canonical layout");
  fmt_cmd->add_option("paths", fmt.paths, "model files or folders")->required();
  fmt_cmd->add_flag("--check", fmt.check,
                    "print the unified diff `--write` would apply (exit 1 when any); write nothing");
  fmt_cmd->add_flag("--write", fmt.write, "rewrite files in place");
  std::string fmt_color = "auto";
  lr::AddColorOption(*fmt_cmd, fmt_color);

  // `verify` and `simulate` live in their own executable, so that `check` does not load the
  // motion-planning, collision and URDF libraries (their dynamic loading alone costs more than
  // a check of the shipped models). `main` hands them over to it before parsing.
  app.add_subcommand("verify",
                     "check taught poses and, on every simulated path, motions and grasps in a "
                     "workcell (IK, collisions, motion planning); `lightrocks verify --help`");
  app.add_subcommand("simulate",
                     "run a process, task or skill in a workcell and print its steps and trace; "
                     "`lightrocks simulate --help`");

  app.add_subcommand("robot",
                     "commands on a robot description: `robot acm` writes its self-collision "
                     "matrix as an SRDF; `lightrocks robot acm --help`");

  app.add_subcommand("report",
                     "check, analyze and (with --workcell) verify and simulate, as one "
                     "self-contained HTML page; `lightrocks report --help`");

  app.add_subcommand("lsp",
                     "the language server for editors (LSP over stdin and stdout); "
                     "`lightrocks lsp --help`");

  lr::StatechartCommandOptions statechart;
  CLI::App* statechart_cmd =
      app.add_subcommand("statechart", "print the hierarchical statechart of a skill, task or process");
  statechart_cmd->add_option("model", statechart.model, "model file or qualified name")->required();
  statechart_cmd->add_option("-I,--include", statechart.roots, "model-path root (repeatable)")
      ->allow_extra_args(false);
  statechart_cmd->add_option("--format", statechart.format, "output format")
      ->check(CLI::IsMember({"json", "dot"}));
  std::string statechart_color = "auto";
  lr::AddColorOption(*statechart_cmd, statechart_color);

  lr::AnalyzeCommandOptions analyze;
  std::string analyze_format = "text", analyze_config;
  CLI::App* analyze_cmd = app.add_subcommand(
      "analyze", "outcome probabilities, expected cycle time and expected action runs of every "
                 "net (exact, sparse LU); gates LR502/LR503 from lightrocks.toml [thresholds]");
  lr::AddAnalyzeOptions(*analyze_cmd, analyze, analyze_format, analyze_config);

  lr::GenerateCommandOptions generate;
  std::string generate_config;
  CLI::App* generate_cmd = app.add_subcommand(
      "generate", "generate code from the statecharts of the given models (`--list` the targets)");
  generate_cmd->add_option("paths", generate.check.check.paths, "model files or folders");
  generate_cmd->add_option("-I,--include", generate.check.check.roots, "model-path root (repeatable)")
      ->allow_extra_args(false);
  generate_cmd->add_option("--target", generate.target, "the target (see --list), or `all`: each under -o DIR/NAME");
  generate_cmd->add_option("-o,--output", generate.output, "the folder to write to");
  generate_cmd->add_flag("--list", generate.list, "list the targets");
  generate_cmd->add_option("--config", generate_config, "configuration file");
  std::string generate_color = "auto";
  lr::AddColorOption(*generate_cmd, generate_color);

  lr::DiffCommandOptions diff;
  CLI::App* diff_cmd = app.add_subcommand(
      "diff", "what a change does between two folders or git revisions: findings new, fixed and "
              "unchanged, semantic changes, and the nets it reaches (docs/ci.md)");
  lr::AddDiffOptions(*diff_cmd, diff);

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
    // `lightrocks` alone prints the usage and the commands too, as a usage error (exit 2).
    return lr::ReportUsageError(app, argc, argv, e, std::cerr);
  }

  if (check_cmd->parsed()) {
    if (!lr::ApplyConfig(config_path, check.check)) return 2;
    if (check.check.paths.empty()) check.check.paths.push_back(".");
    check.format = check_format == "codequality" ? lr::OutputFormat::kCodeQuality
                                                 : lr::FormatNamed(check_format);
    check.color = check.format == lr::OutputFormat::kText &&
                  lr::UseColor(color, check.output.empty() ? STDOUT_FILENO : -1);
    return lr::RunCheckCommand(check, std::cout, std::cerr);
  }
  if (diff_cmd->parsed()) return lr::RunDiffCommand(diff, std::cout, std::cerr);
  if (fmt_cmd->parsed()) {
    if (fmt.check && fmt.write) {
      std::cerr << "lightrocks: error: `--check` and `--write` exclude each other\n";
      return 2;
    }
    fmt.color = lr::UseColor(fmt_color, STDERR_FILENO);
    return lr::RunFmtCommand(fmt, std::cout, std::cerr);
  }
  if (statechart_cmd->parsed()) {
    lr::CheckOptions from_config;
    if (!lr::ApplyConfig("", from_config)) return 2;
    for (const std::string& root : from_config.roots) statechart.roots.push_back(root);
    statechart.color = lr::UseColor(statechart_color, STDERR_FILENO);
    return lr::RunStatechartCommand(statechart, std::cout, std::cerr);
  }
  if (generate_cmd->parsed()) {
    if (!generate.list) {
      if (!lr::ApplyConfig(generate_config, generate.check.check)) return 2;
      if (generate.check.check.paths.empty()) generate.check.check.paths.push_back(".");
    }
    generate.check.color = lr::UseColor(generate_color, STDOUT_FILENO);
    return lr::RunGenerateCommand(generate, std::cout, std::cerr);
  }
  if (analyze_cmd->parsed()) {
    if (!lr::FinishAnalyzeOptions(analyze, analyze_format, analyze_config)) return 2;
    return lr::RunAnalyzeCommand(analyze, std::cout, std::cerr);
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

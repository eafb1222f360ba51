// `lightrocks verify`, `simulate`, `report` and `robot` (run as `lightrocks-verify verify|…` by
// `lightrocks`): the kinematic commands. A separate executable, so that the other sub-commands
// do not load the robot libraries.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "pipeline/diff_kinematic.h"
#include "pipeline/kinematic.h"

namespace {

// The tolerances, parsed by CLI11 as numbers (a value that is none is a usage error, exit 2)
// within ranges that keep a run finite: a resolution of 1 µm would check a motion billions of
// times.
void AddToleranceOptions(CLI::App& app, lr::VerifyCommandOptions& verify) {
  app.add_option("--min-clearance-mm", verify.min_clearance_mm,
                 "minimum clearance in mm (LR607; default 10)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--joint-margin-deg", verify.joint_limit_margin_deg,
                 "joint-limit margin in degrees (LR608; default 5)")
      ->check(CLI::Range(0.0, 90.0));
  app.add_option("--resolution-mm", verify.resolution_mm,
                 "largest robot motion between collision checks in mm (0.1 to 100; default 2)")
      ->check(CLI::Range(0.1, 100.0));
  app.add_option(
         "--motions", verify.motions,
         "how collisions along a motion are checked: `sampled` at the resolution "
         "(default) or `certified` by conservative advancement on distances, leaving no gap")
      ->check(CLI::IsMember({"sampled", "certified"}));
  app.add_option("--plan-iterations", verify.plan_iterations,
                 "RRTConnect iterations of the detour search per colliding motion (1 to "
                 "1000000; default " +
                     std::to_string(lr::kDefaultPlanIterations) + ")")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000}));
  app.add_option("--jobs,-j", verify.jobs,
                 "threads for independent checks: taught poses, PTP motions, detour searches (1 to "
                 "1024; default: every core); the findings are the same for any number")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}));
}

// The options both commands take.
void AddKinematicOptions(CLI::App& app, lr::VerifyCommandOptions& verify, std::string& format,
                         std::string& config, std::string& color) {
  app.add_option("--workcell", verify.check.check.workcell, "the workcell")->required();
  app.add_option("-I,--include", verify.check.check.roots, "model-path root (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--format", format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit"}));
  app.add_option("-o,--output", verify.check.output, "write the report to FILE");
  app.add_flag("--werror", verify.check.werror, "warnings make the run fail (exit 1)");
  AddToleranceOptions(app, verify);
  app.add_option("--package", verify.packages,
                 "resolve package://NAME/… meshes in DIR (NAME=DIR, repeatable)")
      ->allow_extra_args(false);
  app.add_option("--max-cycles", verify.max_cycles,
                 "how often one cycle of a net is run at most on an explored path (K, default 2)")
      ->check(CLI::Range(1, 100));
  app.add_option("--scenario", verify.scenario,
                 "follow the outcomes this file names (docs/simulation.md)");
  app.add_option("--config", config, "configuration file");
  lr::AddColorOption(app, color);
}

int Finish(lr::VerifyCommandOptions& verify, const std::string& format, const std::string& config,
           const std::string& color) {
  if (!lr::ApplyConfig(config, verify.check.check)) return 2;
  if (verify.check.check.paths.empty()) verify.check.check.paths.push_back(".");
  verify.check.format = lr::FormatNamed(format);
  verify.check.color = verify.check.format == lr::OutputFormat::kText &&
                       lr::UseColor(color, verify.check.output.empty() ? STDOUT_FILENO : -1);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lightrocks verify / simulate — the kinematic commands.\n\nExit codes: 0 no "
               "errors, 1 errors found, 2 usage or I/O error.",
               "lightrocks"};
  app.require_subcommand(1);
  lr::VerifyCommandOptions verify;
  std::string verify_format = "text", verify_config, verify_color = "auto";
  CLI::App* verify_cmd = app.add_subcommand(
      "verify",
      "checks that every taught pose the models use is reachable, collision-free and clear in "
      "the workcell, and simulates every process, task and skill given (those no other given "
      "model uses) so that every motion on every path is checked");
  verify_cmd->add_option("paths", verify.check.check.paths, "model files or folders");
  AddKinematicOptions(*verify_cmd, verify, verify_format, verify_config, verify_color);
  verify_cmd->add_option("--explore", verify.explore,
                         "`exhaustive` (default: every branch) or `first` (first outcome only)")
      ->check(CLI::IsMember({"exhaustive", "first"}));

  lr::SimulateCommandOptions simulate;
  simulate.verify.explore = "first";
  std::string simulate_format = "text", simulate_config, simulate_color = "auto";
  CLI::App* simulate_cmd = app.add_subcommand(
      "simulate",
      "runs one process, task or skill in the workcell and prints the executed steps; at each "
      "branch it takes the outcome the scenario names, else the first possible one");
  simulate_cmd->add_option("model", simulate.model, "the process, task or skill (file or name)")
      ->required();
  simulate_cmd->add_option("paths", simulate.verify.check.check.paths,
                           "model files or folders (default: .)");
  AddKinematicOptions(*simulate_cmd, simulate.verify, simulate_format, simulate_config,
                      simulate_color);
  simulate_cmd->add_option("--explore", simulate.verify.explore,
                           "`first` (default) or `exhaustive` (summary of all paths)")
      ->check(CLI::IsMember({"exhaustive", "first"}));
  simulate_cmd->add_option("--trace", simulate.trace, "write the JSON-lines trace to FILE");

  lr::AnalyzeCommandOptions analyze;
  lr::VerifyCommandOptions analyze_verify;  // the workcell and tolerances of the simulation
  std::string analyze_format = "text", analyze_config;
  CLI::App* analyze_cmd = app.add_subcommand(
      "analyze", "outcome probabilities and expected cycle time, with action durations from "
                 "simulating the models in the workcell");
  lr::AddAnalyzeOptions(*analyze_cmd, analyze, analyze_format, analyze_config);
  analyze_cmd->add_option("--workcell", analyze_verify.check.check.workcell, "the workcell")
      ->required();
  analyze_cmd->add_option("--max-cycles", analyze_verify.max_cycles,
                          "cycle bound K of the simulation that measures the durations")
      ->check(CLI::Range(1, 100));

  lr::ReportCommandOptions report;
  std::string report_config;
  CLI::App* report_cmd = app.add_subcommand(
      "report", "check, analyze and (with --workcell) verify and simulate, written as one "
                "self-contained HTML page (docs/report.md)");
  report_cmd->add_option("paths", report.verify.check.check.paths, "model files or folders");
  report_cmd->add_option("-I,--include", report.verify.check.check.roots, "model-path root (repeatable)")
      ->allow_extra_args(false);
  report_cmd->add_option("--workcell", report.verify.check.check.workcell,
                         "the workcell (without it: check and analyze only)");
  report_cmd->add_option("-o,--output", report.output, "the HTML file (default report.html)");
  report_cmd->add_option("--title", report.title, "the page title");
  report_cmd->add_flag("--timestamp", report.timestamp,
                       "write the time into the page (otherwise the same inputs give the same bytes)");
  report_cmd->add_flag("--werror", report.verify.check.werror, "warnings fail the gate too (exit 1)");
  report_cmd->add_option("--scenario", report.verify.scenario,
                         "replay the outcomes this file names (for the first simulated model)");
  report_cmd->add_option("--max-cycles", report.verify.max_cycles, "cycle bound K (default 2)")
      ->check(CLI::Range(1, 100));
  AddToleranceOptions(*report_cmd, report.verify);
  report_cmd->add_option("--package", report.verify.packages, "NAME=DIR for package:// meshes")
      ->allow_extra_args(false);
  report_cmd->add_option("--config", report_config, "configuration file");

  // `diff --workcell`: the diff of `lightrocks`, and the poses and motions the change reaches.
  lr::DiffCommandOptions diff;
  lr::VerifyCommandOptions diff_verify;  // tolerances, packages and K of the verification
  CLI::App* diff_cmd = app.add_subcommand(
      "diff", "what a change does between two folders or git revisions, with the taught poses "
              "and motions of the workcell that the change reaches (docs/ci.md)");
  lr::AddDiffOptions(*diff_cmd, diff);
  AddToleranceOptions(*diff_cmd, diff_verify);
  diff_cmd->add_option("--package", diff_verify.packages, "NAME=DIR for package:// meshes")
      ->allow_extra_args(false);
  diff_cmd->add_option("--max-cycles", diff_verify.max_cycles, "cycle bound K (default 2)")
      ->check(CLI::Range(1, 100));

  // `robot acm`: sampled self-collision matrix of a URDF, written as an SRDF.
  lr::RobotAcmCommandOptions acm;
  std::string acm_samples = "10000", acm_seed = "1";
  CLI::App* robot_cmd = app.add_subcommand("robot", "commands on a robot description");
  robot_cmd->require_subcommand(1);
  CLI::App* acm_cmd = robot_cmd->add_subcommand(
      "acm", "the self-collision matrix of a URDF (every moving joint sampled), written as the "
             "`<disable_collisions>` of an SRDF as MoveIt's setup assistant does");
  acm_cmd->add_option("robot", acm.robot, "the robot's URDF")->required();
  acm_cmd->add_option("--tool", acm.tool, "a tool's URDF, mounted on --mount");
  acm_cmd->add_option("--mount", acm.mount, "the robot link the tool's root is fixed to");
  acm_cmd->add_option("--samples", acm_samples, "random configurations (default 10000)");
  acm_cmd->add_option("--seed", acm_seed, "seed of the random configurations (default 1)");
  acm_cmd->add_option("--package", acm.packages,
                      "resolve package://NAME/… meshes in DIR (NAME=DIR, repeatable)")
      ->allow_extra_args(false);
  acm_cmd->add_option("-o,--output", acm.output,
                      "write the SRDF to FILE (the summary then goes to stdout)");
  std::string acm_color = "auto";
  lr::AddColorOption(*acm_cmd, acm_color);

  // `lsp`: the language server over stdin and stdout (editors/, docs/editors.md).
  std::string lsp_debounce = "20";
  CLI::App* lsp_cmd = app.add_subcommand(
      "lsp", "the language server (Language Server Protocol 3.17) over stdin and stdout, for "
             "editors; the workspace folder's lightrocks.toml gives the model roots");
  bool lsp_stdio = true;  // what editors pass; stdio is the only transport
  lsp_cmd->add_flag("--stdio", lsp_stdio, "talk over stdin and stdout (the default and only transport)");
  lsp_cmd->add_option("--debounce-ms", lsp_debounce,
                      "wait this long after an edit for the next before checking (default 20)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return lr::ReportUsageError(app, argc, argv, e, std::cerr);
  }
  if (lsp_cmd->parsed()) {
    std::uint64_t debounce = 0;
    if (!lr::ParseCountOption("--debounce-ms", lsp_debounce, 0, debounce, std::cerr)) return 2;
    return lr::RunLspCommand(static_cast<int>(std::min<std::uint64_t>(debounce, 60'000)),
                             argv[0]);
  }
  if (diff_cmd->parsed()) {
    const std::optional<lr::VerifyOptions> tolerances =
        lr::ToVerifyOptions(diff_verify, std::cerr);
    if (!tolerances) return 2;
    const int cycles = diff_verify.max_cycles;
    return lr::RunDiffCommand(diff, std::cout, std::cerr, [&](const lr::DiffOptions& options) {
      return lr::RunKinematicDiff(options, *tolerances, cycles);
    });
  }
  if (acm_cmd->parsed()) {
    std::uint64_t samples = 0;
    if (!lr::ParseCountOption("--samples", acm_samples, 1, samples, std::cerr) ||
        !lr::ParseCountOption("--seed", acm_seed, 0, acm.seed, std::cerr)) {
      return 2;
    }
    acm.samples = static_cast<std::size_t>(samples);
    acm.color = lr::UseColor(acm_color, STDERR_FILENO);
    return lr::RunRobotAcmCommand(acm, std::cout, std::cerr);
  }
  if (analyze_cmd->parsed()) {
    if (!lr::FinishAnalyzeOptions(analyze, analyze_format, analyze_config)) return 2;
    analyze.check.check.workcell = analyze_verify.check.check.workcell;
    analyze_verify.check.check = analyze.check.check;
    return lr::RunAnalyzeCommand(
        analyze, std::cout, std::cerr,
        lr::SimulatedDurations(analyze.check.check.workcell, analyze_verify.max_cycles));
  }
  if (report_cmd->parsed()) {
    // The configuration's severities, roots and thresholds, as `analyze` applies them.
    lr::AnalyzeCommandOptions configured;
    configured.check.check = report.verify.check.check;
    if (!lr::FinishAnalyzeOptions(configured, "text", report_config)) return 2;
    report.verify.check.check = configured.check.check;
    report.goals.thresholds = configured.goals.thresholds;
    report.goals.process_thresholds = configured.goals.process_thresholds;
    std::string config_error;
    if (const auto config = lr::LoadConfig(report_config, config_error)) report.config_path = config->path;
    return lr::RunReportCommand(report, std::cout, std::cerr);
  }
  if (verify_cmd->parsed()) {
    if (const int code = Finish(verify, verify_format, verify_config, verify_color); code != 0) {
      return code;
    }
    return lr::RunVerifyCommand(verify, std::cout, std::cerr);
  }
  if (const int code = Finish(simulate.verify, simulate_format, simulate_config, simulate_color);
      code != 0) {
    return code;
  }
  return lr::RunSimulateCommand(simulate, std::cout, std::cerr);
}

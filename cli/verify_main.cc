// `lightrocks verify` (run as `lightrocks-verify` by `lightrocks`): taught poses and motions in
// a workcell. A separate executable, so that the other sub-commands do not load its libraries.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"lightrocks verify — checks that every taught pose the models use is reachable, "
               "collision-free and clear in the workcell, and that every motion between "
               "consecutive motion actions of a skill has a collision-free path.\n\nExit codes: 0 "
               "no errors, 1 errors found, 2 usage or I/O error.",
               "lightrocks verify"};
  lr::VerifyCommandOptions verify;
  std::string verify_format = "text";
  std::string verify_config;
  
  app.add_option("paths", verify.check.check.paths, "model files or folders");
  app.add_option("--workcell", verify.check.check.workcell, "the workcell")->required();
  app.add_option("-I,--include", verify.check.check.roots, "model-path root (repeatable)");
  app.add_option("--format", verify_format, "output format")
      ->check(CLI::IsMember({"text", "json", "sarif", "junit"}));
  app.add_option("-o,--output", verify.check.output, "write the report to FILE");
  app.add_flag("--werror", verify.check.werror, "warnings make the run fail (exit 1)");
  app.add_option("--min-clearance-mm", verify.min_clearance,
                         "minimum clearance in mm (LR607; default 10)")
      ->transform([](std::string value) { return std::to_string(std::stod(value) / 1000); });
  app.add_option("--joint-margin-deg", verify.joint_limit_margin_deg,
                         "joint-limit margin in degrees (LR608; default 5)");
  app.add_option("--resolution-mm", verify.resolution,
                         "largest robot motion between collision checks in mm (default 2)")
      ->transform([](std::string value) { return std::to_string(std::stod(value) / 1000); });
  app.add_option("--plan-budget", verify.plan_budget,
                         "seconds of motion planning per colliding motion (default 1)");
  app.add_option("--package", verify.packages,
                         "resolve package://NAME/… meshes in DIR (NAME=DIR, repeatable)");
  app.add_option("--config", verify_config, "configuration file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "lightrocks: error: " << e.what() << " (see `lightrocks verify --help`)\n";
    return 2;
  }
  if (!lr::ApplyConfig(verify_config, verify.check.check)) return 2;
  if (verify.check.check.paths.empty()) verify.check.check.paths.push_back(".");
  verify.check.format = lr::FormatNamed(verify_format);
  return lr::RunVerifyCommand(verify, std::cout, std::cerr);
}

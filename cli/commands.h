#pragma once
/// The sub-commands behind `lightrocks`, callable in-process (tests use them directly).
/// Each returns the process exit code: 0 no errors, 1 errors found, 2 usage or I/O error.

#include <optional>
#include "verification/verify_options.h"
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/outcome_stats.h"
#include "analysis/probability.h"
#include "pipeline/analyze.h"
#include "pipeline/check.h"
#include "pipeline/config.h"
#include "pipeline/diff.h"

namespace CLI {
class App;
}  // namespace CLI

namespace lr {

enum class OutputFormat { kText, kJson, kSarif, kJunit, kCodeQuality };

struct CheckCommandOptions {
  CheckOptions check;
  OutputFormat format = OutputFormat::kText;
  bool color = false;
  std::string output;          // write the report here instead of stdout
  bool werror = false;         // warnings fail the run too
  std::string baseline;        // report only findings not in this baseline
  std::string write_baseline;  // record the current findings' fingerprints here
};

int RunCheckCommand(const CheckCommandOptions& options, std::ostream& out, std::ostream& err);
/// Renders a finished run in the chosen format (with `tables` after the text findings, and the
/// JSON object `json_results` as the report's `results` member) and returns the exit code.
int EmitRun(CheckRun& run, const CheckCommandOptions& options, const std::string& tables,
            std::ostream& out, std::ostream& err, const std::string& json_results = {});

struct VerifyCommandOptions {
  CheckCommandOptions check;  // check.check.workcell is the workcell
  // In the units of the command line; ToVerifyOptions converts them once.
  double min_clearance_mm = 10;
  double joint_limit_margin_deg = 5;
  double resolution_mm = 2;
  std::string motions = "sampled";  // `--motions`: sampled | certified
  std::size_t plan_iterations = kDefaultPlanIterations;  // RRTConnect iterations per detour
  std::size_t jobs = 0;  // `--jobs`: threads for independent checks, 0 every core
  std::vector<std::string> packages;  // NAME=DIR
  std::string explore = "exhaustive";  // exhaustive | first | scenario (with `scenario`)
  int max_cycles = 2;                  // K
  std::string scenario;                // scenario file
};

int RunVerifyCommand(const VerifyCommandOptions& options, std::ostream& out, std::ostream& err);

/// The tolerances and folders of `verify`, `simulate` and `report` in the units verification
/// uses; nullopt after a usage error written to `err`.
std::optional<VerifyOptions> ToVerifyOptions(const VerifyCommandOptions& options,
                                             std::ostream& err);

struct SimulateCommandOptions {
  VerifyCommandOptions verify;  // workcell, models, tolerances; explore defaults to `first`
  std::string model;            // the process, task or skill to run (file or qualified name)
  std::string trace;            // write the JSON-lines trace here
};

int RunSimulateCommand(const SimulateCommandOptions& options, std::ostream& out,
                       std::ostream& err);

struct AnalyzeCommandOptions {
  CheckCommandOptions check;
  std::string outcome_stats;  // CSV `path,outcome,count`
  AnalysisGoals goals;        // lightrocks.toml [thresholds], `--failure-paths`
  std::string color = "auto";  // `--color`: auto | always | never, resolved into check.color
};

/// `durations`: measured action durations (`analyze --workcell` in lightrocks-verify).
int RunAnalyzeCommand(const AnalyzeCommandOptions& options, std::ostream& out, std::ostream& err,
                      const DurationSource& durations = {});

/// `lightrocks report` (lightrocks-verify): check, analyze and, with a workcell, verify and
/// simulate, written as one self-contained HTML page (docs/report.md).
struct ReportCommandOptions {
  VerifyCommandOptions verify;    // models, roots, severities; the workcell is optional here
  AnalysisGoals goals;            // thresholds and failure paths
  std::string output = "report.html";
  std::string title;              // default: the top-level processes and the folders given
  bool timestamp = false;         // write the time into the page (otherwise byte-deterministic)
  std::string config_path;        // the configuration file used, for the summary
};

int RunReportCommand(const ReportCommandOptions& options, std::ostream& out, std::ostream& err);

struct GenerateCommandOptions {
  CheckCommandOptions check;
  std::string target;  // a generator's name
  std::string output;  // the folder
  bool list = false;   // list the targets
};

int RunGenerateCommand(const GenerateCommandOptions& options, std::ostream& out, std::ostream& err);

struct FmtCommandOptions {
  std::vector<std::string> paths;
  bool check = false;  // print the unified diff `write` would apply (exit 1); change nothing
  bool write = false;  // rewrite files in place
  bool color = false;  // colour the syntax findings (on stderr)
};

int RunFmtCommand(const FmtCommandOptions& options, std::ostream& out, std::ostream& err);

struct StatechartCommandOptions {
  std::string model;  // a model file, or a qualified name looked up in `roots`
  std::vector<std::string> roots;
  std::string format = "json";  // json | dot
  bool color = false;           // colour the findings (on stderr)
};

int RunStatechartCommand(const StatechartCommandOptions& options, std::ostream& out,
                         std::ostream& err);

/// `lightrocks robot acm` (lightrocks-verify): the self-collision matrix of a robot (and a tool
/// mounted on it) as an SRDF of `<disable_collisions>`, as MoveIt's setup assistant writes it.
struct RobotAcmCommandOptions {
  std::string robot;                  // the robot's URDF
  std::string tool;                   // a tool's URDF, empty for none
  std::string mount;                  // the robot link the tool is mounted on
  std::vector<std::string> packages;  // NAME=DIR
  std::size_t samples = 10'000;       // random configurations, at least 1
  std::uint64_t seed = 1;
  std::string output;                 // the SRDF file; empty: stdout (the summary goes to stderr)
  bool color = false;                 // colour the findings (on stderr)
};

int RunRobotAcmCommand(const RobotAcmCommandOptions& options, std::ostream& out,
                       std::ostream& err);

/// `lightrocks diff BASE HEAD [PATH…]` (docs/guide.md, docs/ci.md).
struct DiffCommandOptions {
  DiffOptions diff;
  std::string format = "text";  // text | markdown | json | sarif | codequality
  std::string output;           // write the report here instead of stdout
  std::vector<std::string> also;  // FORMAT=FILE: more reports of the same diff
  std::string color = "auto";   // `--color`, for the text format
};

/// The options of `diff` (both executables; `lightrocks-verify` adds the tolerances of
/// `--workcell`).
void AddDiffOptions(CLI::App& app, DiffCommandOptions& options);

/// How a diff is made: RunDiff, or with a workcell RunKinematicDiff (lightrocks-verify).
using DiffRunner = std::function<DiffResult(const DiffOptions& options)>;

/// Exit 0 when the change passes, 1 when it adds a failing finding or crosses a `[diff]` gate,
/// 2 when BASE, HEAD, a path or the configuration cannot be read.
int RunDiffCommand(const DiffCommandOptions& options, std::ostream& out, std::ostream& err,
                   const DiffRunner& runner = {});

/// Reads `text`, the value of option `flag`, as a whole decimal number of at least `min`; false
/// after a one-line error on `err`.
bool ParseCountOption(std::string_view flag, std::string_view text, std::uint64_t min,
                      std::uint64_t& value, std::ostream& err);

/// `code` empty with `all` set: every explanation as one Markdown document (docs/diagnostics.md).
int RunExplainCommand(const std::string& code, bool all, std::ostream& out, std::ostream& err);

/// `lightrocks lsp` (lightrocks-verify): the language server on stdin and stdout until `exit`.
/// `argv0` finds the diagnostics reference the codes link to.
int RunLspCommand(int debounce_ms, const char* argv0);

}  // namespace lr

#pragma once
/// `analyze` as a function of options and (possibly in-memory) sources, returning typed results
/// that the command line renders, the report draws and the tests inspect: check → outcome
/// statistics → the probabilistic analysis of every requested net, with the gates (LR502, LR503)
/// and the statistics that name nothing (LR504). Nothing here writes to a stream.

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/outcome_stats.h"
#include "analysis/probability.h"
#include "pipeline/check.h"
#include "pipeline/config.h"

namespace lr {

/// What the analysis is asked beyond the check: the configuration's thresholds and success
/// outcomes, and how many failure paths to list.
struct AnalysisGoals {
  Thresholds thresholds;                                 // `[thresholds]`
  std::map<std::string, Thresholds> process_thresholds;  // `[thresholds.NAME]`
  std::size_t failure_paths = 3;
};

struct AnalyzeOptions {
  CheckOptions check;
  std::string outcome_stats;  // CSV `path,outcome,count`, read through check.overlays too
  AnalysisGoals goals;
};

/// Mean action durations by instance path (`Root/task/skill/action`) measured for the run, or
/// nullopt when there is nothing to measure them in (the workcell is missing). The kinematic
/// pipeline gives one (SimulatedActionDurations); the analysis itself simulates nothing.
using DurationSource =
    std::function<std::optional<std::map<std::string, double>>(CheckRun&, DiagnosticSink&)>;

/// Why an analysis did not get to the nets; kNone when it did.
enum class AnalyzeProblem {
  kNone,
  kIo,                 // a fatal I/O problem of the check (in run->io_problems)
  kStatsUnreadable,    // the outcome statistics file cannot be read
  kNoDurations,        // the duration source had nothing to measure in
};

struct AnalyzeResult {
  std::unique_ptr<CheckRun> run;  // with the analysis's findings adopted, sorted
  AnalyzeProblem problem = AnalyzeProblem::kNone;
  std::string problem_message;  // one line, for the problems other than kIo
  std::vector<NetProbabilities> nets;  // every requested net, by qualified name

  bool ok() const { return problem == AnalyzeProblem::kNone; }
};

/// `analyze`: the requested nets of the check of `options.check`, with durations from
/// `durations` when given (else each action's declared `duration`, else zero).
AnalyzeResult RunAnalysis(const AnalyzeOptions& options, const DurationSource& durations = {});

/// The analysis's options for `goals`: the success outcomes, per net where configured, and the
/// failure paths.
ProbabilityOptions ProbabilityOptionsFor(const AnalysisGoals& goals);

/// The analysis of every requested net of a finished check, sorted by qualified name, and the
/// gates into `sink`: the thresholds apply to the requested nets no other requested net uses
/// (the processes of a library) and to every net with a `[thresholds.NAME]` table of its own.
std::vector<NetProbabilities> AnalyzeRequestedNets(const CheckRun& run, const AnalysisGoals& goals,
                                                   const OutcomeStats* stats,
                                                   const std::map<std::string, double>* durations,
                                                   DiagnosticSink& sink);

}  // namespace lr

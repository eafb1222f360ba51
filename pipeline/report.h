#pragma once
/// `report` as a function of options and (possibly in-memory) sources: check, the probabilistic
/// analysis and, with a workcell, verify, the exhaustive simulation and a replayed run, gathered
/// into the data of the HTML page (reports/html/report_data.h), which the command line renders
/// and the tests inspect. Nothing here writes to a stream or a file.

#include <memory>
#include <string>
#include <vector>

#include "pipeline/analyze.h"
#include "pipeline/check.h"
#include "reports/html/report_data.h"
#include "verification/verify_options.h"

namespace lr {

struct ReportOptions {
  CheckOptions check;        // check.workcell is optional here: without it, no kinematics
  VerifyOptions verify;      // tolerances in SI units
  int max_cycles = 2;        // K of the simulations
  std::string scenario_path;  // the replayed run's outcomes, for the first simulated model
  AnalysisGoals goals;
  bool werror = false;      // warnings fail the gate too
  std::string title;        // empty: the top-level nets and the folders given
  std::string timestamp;    // written into the page as given; empty: none (deterministic)
  std::string config_path;  // the configuration file used, for the summary; empty: none
};

/// Why a report was not gathered; kNone when it was.
enum class ReportProblem {
  kNone,
  kIo,                  // a fatal I/O problem of the check (in run->io_problems)
  kNoWorkcell,          // the workcell file is loaded and clean but holds no workcell
  kScenarioUnreadable,
};

struct ReportResult {
  std::unique_ptr<CheckRun> run;  // with the findings of every phase adopted, sorted
  ReportProblem problem = ReportProblem::kNone;
  std::string problem_message;  // one line, for the problems other than kIo
  html::ReportData data;        // the page's data, complete when ok()

  bool ok() const { return problem == ReportProblem::kNone; }
};

/// Options for the report of `paths` against `roots`, in the workcell at `workcell` when it is
/// not empty, with the mesh folders set as `verify` sets them and everything else at its
/// default.
ReportOptions ReportOptionsFor(std::vector<std::string> paths, std::vector<std::string> roots,
                               std::string workcell);

ReportResult GatherReport(const ReportOptions& options);

}  // namespace lr

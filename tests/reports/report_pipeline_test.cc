// The report and analyze pipelines as a library (pipeline/report.h, pipeline/analyze.h): fed
// in-memory sources as an editor's buffers, and their problems as typed results rather than
// messages on a stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "frontend/overlays.h"
#include "pipeline/analyze.h"
#include "pipeline/report.h"

namespace lr {
namespace {

const std::string kRoot = LR_SOURCE_DIR;
const std::string kScrewing = kRoot + "/models/assembly/screwing";
const std::string kCell = kRoot + "/models/cells/ScrewCell.workcell";

bool HasCode(const std::vector<Diagnostic>& diagnostics, Code code) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [code](const Diagnostic& d) { return d.code == code; });
}

// An unsaved buffer of the shipped process with its retry's failure left unhandled.
std::string BrokenProcessBuffer() {
  return "package assembly.screwing;\n\nimport domain.Assembly;\n\n"
         "process ScrewAssembly {\n  parameters {\n    Workpiece screw;\n  }\n"
         "  outcomes assembled, failed;\n\n  GraspAndScrew first;\n  GraspAndScrew retry;\n\n"
         "  start -> first (aboveScrew = @aboveScrew, screwPose = @graspScrew, "
         "aboveThread = @aboveThread, threadPose = @thread);\n"
         "  first:placed -> assembled;\n"
         "  first:notPlaced -> retry (aboveScrew = @aboveScrew, screwPose = @graspScrew, "
         "aboveThread = @aboveThread, threadPose = @thread);\n"
         "  retry:placed -> assembled;\n}\n";
}

TEST(ReportPipeline, GathersFromAnUnsavedBufferWithoutTouchingTheFile) {
  SourceOverlays overlays;
  overlays.Set(kScrewing + "/ScrewAssembly.process", BrokenProcessBuffer());
  ReportOptions options = ReportOptionsFor({kScrewing, kCell}, {kRoot + "/models"}, kCell);
  options.check.overlays = &overlays;
  const ReportResult result = GatherReport(options);
  ASSERT_TRUE(result.ok()) << result.problem_message;
  // The buffer's LR404 (retry:notPlaced unhandled) is on the page, and the gate fails on it.
  EXPECT_TRUE(HasCode(result.run->diagnostics, Code::LR404));
  EXPECT_FALSE(result.data.gate_passed);
  EXPECT_TRUE(std::any_of(result.data.findings.begin(), result.data.findings.end(),
                          [](const html::Finding& f) { return f.code == "LR404"; }));
  // The kinematic part ran on the workcell: every taught pose has a row, and there are motions.
  EXPECT_FALSE(result.data.poses.empty());
  EXPECT_FALSE(result.data.motions.empty());
  EXPECT_FALSE(result.data.traces.empty());
  // The configuration rows show the tolerances in the units users give them.
  const auto row = std::find_if(result.data.config.begin(), result.data.config.end(),
                                [](const auto& r) { return r.first == "minimum clearance"; });
  ASSERT_NE(row, result.data.config.end());
  EXPECT_EQ(row->second, "10 mm");
}

TEST(ReportPipeline, ProblemsAreTypedResults) {
  // A clean file that holds no workcell.
  ReportOptions no_cell = ReportOptionsFor({kScrewing}, {kRoot + "/models"},
                                           kRoot + "/models/lbr/LBR.cd");
  no_cell.check.paths.push_back(kRoot + "/models/lbr/LBR.cd");
  const ReportResult a = GatherReport(no_cell);
  EXPECT_EQ(a.problem, ReportProblem::kNoWorkcell);
  EXPECT_NE(a.problem_message.find("holds no workcell"), std::string::npos) << a.problem_message;

  ReportOptions scenario = ReportOptionsFor({kScrewing, kCell}, {kRoot + "/models"}, kCell);
  scenario.scenario_path = "/nonexistent/lr-report-test.scenario";
  const ReportResult b = GatherReport(scenario);
  EXPECT_EQ(b.problem, ReportProblem::kScenarioUnreadable);

  ReportOptions missing = ReportOptionsFor({"/nonexistent/lr-report-test"}, {}, "");
  const ReportResult c = GatherReport(missing);
  EXPECT_EQ(c.problem, ReportProblem::kIo);
  EXPECT_TRUE(c.run->has_fatal_io_problem());
}

TEST(ReportPipeline, ReplaysAScenarioFromMemory) {
  SourceOverlays overlays;
  const std::string path = kRoot + "/lr-in-memory.scenario";  // no such file on disk
  overlays.Set(path, "first/pick/grasp missed\nretry/pick/grasp grasped\n"
                     "retry/place/seat inContact\nretry/screwing/spin tightened\n");
  ReportOptions options = ReportOptionsFor({kScrewing, kCell}, {kRoot + "/models"}, kCell);
  options.check.overlays = &overlays;
  options.scenario_path = path;
  const ReportResult result = GatherReport(options);
  ASSERT_TRUE(result.ok()) << result.problem_message;
  EXPECT_FALSE(HasCode(result.run->diagnostics, Code::LR614));
  ASSERT_FALSE(result.data.traces.empty());
}

TEST(AnalyzePipeline, OutcomeStatisticsFromMemoryAndTheirFindings) {
  SourceOverlays overlays;
  const std::string stats = kRoot + "/lr-in-memory-stats.csv";  // no such file on disk
  overlays.Set(stats, "path,outcome,count\n"
                      "ScrewAssembly/first/pick/grasp,grasped,90\n"
                      "ScrewAssembly/first/pick/grasp,missed,10\n"
                      "ScrewAssembly/nosuch/grasp,grasped,1\n");
  AnalyzeOptions options;
  options.check = CheckOptionsFor({kScrewing}, {kRoot + "/models"});
  options.check.overlays = &overlays;
  options.outcome_stats = stats;
  const AnalyzeResult result = RunAnalysis(options);
  ASSERT_TRUE(result.ok()) << result.problem_message;
  // LR504 for the path that names no action instance, on its line of the CSV.
  const auto lr504 = std::find_if(result.run->diagnostics.begin(), result.run->diagnostics.end(),
                                  [](const Diagnostic& d) { return d.code == Code::LR504; });
  ASSERT_NE(lr504, result.run->diagnostics.end());
  EXPECT_NE(lr504->message.find("ScrewAssembly/nosuch/grasp"), std::string::npos);
  // Every requested net is analysed, in qualified-name order, and their outcomes add up to 1.
  ASSERT_FALSE(result.nets.empty());
  EXPECT_TRUE(std::is_sorted(result.nets.begin(), result.nets.end(),
                             [](const NetProbabilities& a, const NetProbabilities& b) {
                               return a.model->qualified_name < b.model->qualified_name;
                             }));
  for (const NetProbabilities& net : result.nets) {
    ASSERT_TRUE(net.solved) << net.model->qualified_name << ": " << net.error;
    double total = net.stuck + net.livelock;
    for (const auto& [outcome, p] : net.outcomes) total += p;
    EXPECT_NEAR(total, 1.0, 1e-9) << net.model->qualified_name;
  }

  options.outcome_stats = kRoot + "/lr-no-such-stats.csv";
  EXPECT_EQ(RunAnalysis(options).problem, AnalyzeProblem::kStatsUnreadable);

  // A duration source with nothing to measure in stops the analysis.
  options.outcome_stats.clear();
  const AnalyzeResult without = RunAnalysis(
      options, [](CheckRun&, DiagnosticSink&) -> std::optional<std::map<std::string, double>> {
        return std::nullopt;
      });
  EXPECT_EQ(without.problem, AnalyzeProblem::kNoDurations);
}

}  // namespace
}  // namespace lr

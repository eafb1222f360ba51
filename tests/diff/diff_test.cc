// `lightrocks diff` through the library (pipeline/diff.h) on the commits of diff_repo.h: each
// commit against its parent lists exactly the changes it makes.
#include "pipeline/diff.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>

#include "pipeline/git_tree.h"
#include "reports/diff_report.h"
#include "reports/location.h"
#include "tests/diff/diff_repo.h"
#include "tests/missing_tool.h"

namespace lr {
namespace {

using testing_diff::Repo;

class DiffTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { repo_ = new Repo(testing_diff::BuildRepo()); }
  static void TearDownTestSuite() {
    delete repo_;  // the repository stays for the next test process (diff_repo.h)
    repo_ = nullptr;
  }
  void SetUp() override {
    if (!testing_diff::HaveGit()) LR_MISSING_TOOL() << repo_->why;
    ASSERT_TRUE(repo_->ok) << repo_->why;
  }
  static DiffResult Diff(const std::string& from, const std::string& to,
                         std::vector<std::string> paths = {}) {
    DiffOptions options;
    options.base = repo_->commit.at(from);
    options.head = repo_->commit.at(to);
    options.repository = repo_->dir.string();
    options.paths = std::move(paths);
    return RunDiff(options);
  }
  static Repo* repo_;
};

Repo* DiffTest::repo_ = nullptr;

// Each list of a result as short lines, for exact comparisons.
std::vector<std::string> Findings(const DiffResult& diff, FindingState state) {
  std::vector<std::string> out;
  for (const FindingChange& f : diff.findings) {
    if (f.state != state) continue;
    const Location at = Locate(diff.sources, f.finding.span);
    out.push_back(std::string(Info(f.finding.code).name) + " " + at.path + ":" +
                  std::to_string(at.start.line));
  }
  return out;
}

std::vector<std::string> Models(const DiffResult& diff) {
  std::vector<std::string> out;
  for (const ModelChange& m : diff.models) {
    out.push_back(std::string(Spelling(m.kind)) + " " + m.name +
                  (m.previous_name.empty() ? "" : " was " + m.previous_name));
  }
  return out;
}

std::vector<std::string> Files(const DiffResult& diff) {
  std::vector<std::string> out;
  for (const FileChange& f : diff.files) {
    out.push_back(std::string(Spelling(f.kind)) + " " + f.base_path + " " + f.head_path);
  }
  return out;
}

std::vector<std::string> Reached(const DiffResult& diff) {
  std::vector<std::string> out;
  for (const ReachedModel& r : diff.reached) out.push_back(r.name + (r.top_level ? " (top)" : ""));
  return out;
}

std::vector<std::string> Reachability(const DiffResult& diff) {
  std::vector<std::string> out;
  for (const ReachabilityChange& r : diff.reachability) {
    out.push_back(r.model +
                  (r.subject == ReachabilityChange::Subject::kNode ? " node " : " outcome ") +
                  r.name + (r.reachable ? " reachable" : " unreachable"));
  }
  return out;
}

std::vector<std::string> Code(const DiffResult& diff) {
  std::vector<std::string> out;
  for (const GeneratedCodeChange& c : diff.generated_code) out.push_back(c.model);
  return out;
}

const ProbabilityChange* Find(const DiffResult& diff, const std::string& model,
                              ProbabilityChange::Quantity quantity,
                              const std::string& outcome = "") {
  for (const ProbabilityChange& p : diff.probabilities) {
    if (p.model == model && p.quantity == quantity && p.outcome == outcome) return &p;
  }
  return nullptr;
}

using Lines = std::vector<std::string>;
constexpr const char* kScrewing = "models/assembly/screwing/Screwing.skill";

TEST_F(DiffTest, TypoFixInACommentChangesOneModelAndNothingItDoes) {
  const DiffResult diff = Diff("shipped", "typo");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  EXPECT_EQ(Files(diff), Lines({std::string("modified ") + kScrewing + " " + kScrewing}));
  EXPECT_EQ(Models(diff), Lines({"modified assembly.screwing.Screwing"}));
  // Screwing is a node of GraspAndScrew (ScrewAssembly) and of the lightbulb study's ScrewBulb.
  EXPECT_EQ(Reached(diff),
            Lines({"assembly.lightbulb.ScrewBulb", "assembly.lightbulb.ScrewInLightbulb (top)",
                   "assembly.screwing.GraspAndScrew", "assembly.screwing.ScrewAssembly (top)"}));
  EXPECT_TRUE(diff.reachability.empty());
  EXPECT_TRUE(diff.probabilities.empty());
  EXPECT_TRUE(diff.generated_code.empty());  // comments are not generated
  EXPECT_EQ(diff.Count(FindingState::kNew), 0u);
  EXPECT_EQ(diff.Count(FindingState::kAbsent), 0u);
  EXPECT_EQ(diff.Count(FindingState::kUpdated), 0u);
  EXPECT_FALSE(diff.failed());
  EXPECT_TRUE(diff.base.revision);
  EXPECT_EQ(diff.base.commit, repo_->commit.at("shipped"));
}

TEST_F(DiffTest, DroppedTransition) {
  const DiffResult diff = Diff("typo", "dropped");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  EXPECT_EQ(Models(diff), Lines({"modified assembly.screwing.Screwing"}));
  EXPECT_EQ(Reached(diff),
            Lines({"assembly.lightbulb.ScrewBulb", "assembly.lightbulb.ScrewInLightbulb (top)",
                   "assembly.screwing.GraspAndScrew", "assembly.screwing.ScrewAssembly (top)"}));
  // `release` has no way on; what only it led to can no longer be reached (reported at the
  // root, LR403, not as more LR404s), and the retry loop through it is gone.
  const std::string at = std::string(kScrewing) + ":";
  EXPECT_EQ(Findings(diff, FindingState::kNew),
            Lines({"LR404 " + at + "11", "LR403 " + at + "12", "LR403 " + at + "13"}));
  EXPECT_EQ(Findings(diff, FindingState::kAbsent), Lines({"LR409 " + at + "20"}));
  EXPECT_EQ(Findings(diff, FindingState::kUpdated), Lines({}));
  EXPECT_EQ(diff.Count(FindingState::kUnchanged), diff.base.notes - 1);
  EXPECT_EQ(Reachability(diff), Lines({"assembly.screwing.Screwing node back unreachable",
                                       "assembly.screwing.Screwing node regrasp unreachable"}));
  EXPECT_EQ(Code(diff), Lines({"assembly.screwing.Screwing"}));
  // Spin: tightened 0.7, notTightened 0.2, pushed and pulled 0.05; the regrasp closed 0.9. Before,
  // every notTightened came round again: fixed = 0.7 / (1 - 0.2 * 0.9); now it is stuck.
  const ProbabilityChange* success =
      Find(diff, "assembly.screwing.Screwing", ProbabilityChange::Quantity::kSuccessProbability);
  ASSERT_NE(success, nullptr);
  EXPECT_NEAR(success->before, 0.7 / 0.82, 1e-12);
  EXPECT_NEAR(success->after, 0.7, 1e-12);
  EXPECT_EQ(success->crossed, ProbabilityChange::Gate::kNone);  // not top level
  const ProbabilityChange* failed =
      Find(diff, "assembly.screwing.Screwing", ProbabilityChange::Quantity::kOutcomeProbability,
           "failed");
  ASSERT_NE(failed, nullptr);
  EXPECT_NEAR(failed->before, 0.12 / 0.82, 1e-12);
  EXPECT_NEAR(failed->after, 0.1, 1e-12);
  // The gate (0.01) holds for the top-level processes only.
  const ProbabilityChange* process = Find(diff, "assembly.screwing.ScrewAssembly",
                                          ProbabilityChange::Quantity::kSuccessProbability);
  ASSERT_NE(process, nullptr);
  EXPECT_EQ(process->crossed, ProbabilityChange::Gate::kSuccessDrop);
  EXPECT_DOUBLE_EQ(process->limit, 0.01);
  EXPECT_EQ(diff.CrossedGates(), 2u);
  EXPECT_EQ(diff.FailingNewFindings(), 1u);
  EXPECT_TRUE(diff.failed());
}

TEST_F(DiffTest, ChangedLikelihood) {
  const DiffResult diff = Diff("dropped", "likely");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  EXPECT_EQ(Models(diff), Lines({"modified assembly.screwing.Spin"}));
  EXPECT_EQ(Reached(diff),
            Lines({"assembly.lightbulb.ScrewBulb", "assembly.lightbulb.ScrewInLightbulb (top)",
                   "assembly.screwing.GraspAndScrew", "assembly.screwing.ScrewAssembly (top)",
                   "assembly.screwing.Screwing"}));
  EXPECT_EQ(diff.Count(FindingState::kNew) + diff.Count(FindingState::kAbsent) +
                diff.Count(FindingState::kUpdated),
            0u);
  EXPECT_EQ(Reachability(diff), Lines({}));
  EXPECT_EQ(Code(diff), Lines({}));  // likelihoods are not in the generated code
  std::set<std::string> changed;
  for (const ProbabilityChange& p : diff.probabilities) changed.insert(p.model);
  EXPECT_EQ(changed, (std::set<std::string>{
                         "assembly.lightbulb.ScrewBulb", "assembly.lightbulb.ScrewInLightbulb",
                         "assembly.screwing.GraspAndScrew", "assembly.screwing.ScrewAssembly",
                         "assembly.screwing.Screwing"}));
  // Since the dropped transition, `notTightened` is stuck: fixed is `tightened` alone.
  const ProbabilityChange* fixed = Find(diff, "assembly.screwing.Screwing",
                                        ProbabilityChange::Quantity::kOutcomeProbability, "fixed");
  ASSERT_NE(fixed, nullptr);
  EXPECT_NEAR(fixed->before, 0.7, 1e-12);
  EXPECT_NEAR(fixed->after, 0.6, 1e-12);
  EXPECT_NEAR(fixed->absolute(), -0.1, 1e-12);
  EXPECT_NEAR(*fixed->relative(), -1.0 / 7, 1e-12);
  EXPECT_EQ(Find(diff, "assembly.screwing.Screwing",
                 ProbabilityChange::Quantity::kOutcomeProbability, "failed"),
            nullptr);                  // pushed and pulled: 0.05 each, as before
  EXPECT_EQ(diff.CrossedGates(), 2u);  // both top-level processes lose more than 0.01
  EXPECT_TRUE(diff.failed());
}

TEST_F(DiffTest, MovedTaughtPoseWithoutTheWorkcellChangesOnlyTheWorkcell) {
  const DiffResult diff = Diff("likely", "pose");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  EXPECT_EQ(Files(diff),
            Lines({"modified models/cells/ScrewCell.workcell models/cells/ScrewCell.workcell"}));
  EXPECT_EQ(Models(diff), Lines({"modified cells.ScrewCell"}));
  EXPECT_EQ(Reached(diff), Lines({}));
  EXPECT_TRUE(diff.reachability.empty() && diff.probabilities.empty() &&
              diff.generated_code.empty());
  EXPECT_FALSE(diff.kinematic);
  EXPECT_FALSE(diff.failed());
}

TEST_F(DiffTest, RenamedFileKeepsItsFindings) {
  const DiffResult diff = Diff("pose", "renamed");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  EXPECT_EQ(Files(diff), Lines({"renamed models/assembly/screwing/Screwing.skill "
                                "lib/assembly/screwing/Screwing.skill"}));
  EXPECT_FALSE(diff.files[0].text_changed);
  EXPECT_EQ(Models(diff), Lines({"renamed assembly.screwing.Screwing"}));
  EXPECT_EQ(Reached(diff), Lines({}));  // the same model under the same name: nothing changes
  EXPECT_EQ(diff.Count(FindingState::kNew), 0u);
  EXPECT_EQ(diff.Count(FindingState::kAbsent), 0u);
  EXPECT_EQ(diff.Count(FindingState::kUpdated), 0u);
  EXPECT_EQ(diff.Count(FindingState::kUnchanged),
            diff.head.errors + diff.head.warnings + diff.head.notes);
  const std::string at = "lib/assembly/screwing/Screwing.skill:";
  std::vector<std::string> moved;
  for (const std::string& line : Findings(diff, FindingState::kUnchanged)) {
    if (line.find("Screwing.skill") != std::string::npos) moved.push_back(line);
  }
  EXPECT_EQ(moved, Lines({"LR404 " + at + "11", "LR403 " + at + "12", "LR403 " + at + "13"}));
  EXPECT_FALSE(diff.failed());
}

TEST_F(DiffTest, OverSeveralCommitsTheChangesAddUp) {
  const DiffResult diff = Diff("shipped", "renamed");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  // git pairs the edited, moved Screwing.skill by its similarity.
  EXPECT_EQ(
      Files(diff),
      Lines({"renamed models/assembly/screwing/Screwing.skill lib/assembly/screwing/Screwing.skill",
             "modified models/assembly/screwing/Spin.action models/assembly/screwing/Spin.action",
             "modified models/cells/ScrewCell.workcell models/cells/ScrewCell.workcell"}));
  EXPECT_EQ(Findings(diff, FindingState::kNew).size(), 3u);
  EXPECT_EQ(Findings(diff, FindingState::kAbsent),
            Lines({"LR409 models/assembly/screwing/Screwing.skill:20"}));
  EXPECT_EQ(Models(diff), Lines({"renamed assembly.screwing.Screwing",
                                 "modified assembly.screwing.Spin", "modified cells.ScrewCell"}));
  EXPECT_EQ(Code(diff), Lines({"assembly.screwing.Screwing"}));
}

TEST_F(DiffTest, PathsRestrictTheComparison) {
  // Only the stacking study: the change to Screwing is context, not compared.
  const DiffResult diff = Diff("typo", "dropped", {"models/assembly/stacking"});
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  EXPECT_EQ(diff.Count(FindingState::kNew), 0u);
  EXPECT_EQ(diff.head.files, 5u);
  // A path in neither version is an error, one in one version only is compared as empty.
  const DiffResult none = Diff("typo", "dropped", {"no/such/folder"});
  EXPECT_EQ(none.problem, DiffProblem::kIo);
  EXPECT_EQ(none.problem_message.find('\n'), std::string::npos);
  const DiffResult added = Diff("pose", "renamed", {"lib/assembly"});
  ASSERT_TRUE(added.ok()) << added.problem_message;
  EXPECT_EQ(added.base.files, 0u);
  EXPECT_EQ(added.head.files, 1u);
}

TEST_F(DiffTest, AbsolutePathsOfTheWorkTreeAreThoseOfTheRevision) {
  // The work tree holds `renamed`; compared by its absolute path the stacking study of two older
  // revisions is read from them, not from the disk.
  const std::string absolute = (repo_->dir / "models/assembly/screwing").string();
  const DiffResult by_absolute = Diff("typo", "dropped", {absolute});
  const DiffResult by_relative = Diff("typo", "dropped", {"models/assembly/screwing"});
  ASSERT_TRUE(by_absolute.ok()) << by_absolute.problem_message;
  ASSERT_TRUE(by_relative.ok()) << by_relative.problem_message;
  EXPECT_EQ(RenderDiffJson(by_absolute), RenderDiffJson(by_relative));
  EXPECT_EQ(by_absolute.Count(FindingState::kNew), 3u);
  // A path outside the repository would be the disk's in both versions: a problem.
  for (const std::string& outside : {std::string("/"), std::string("../../..")}) {
    const DiffResult diff = Diff("typo", "dropped", {outside});
    EXPECT_EQ(diff.problem, DiffProblem::kIo) << outside;
    EXPECT_NE(diff.problem_message.find("lies outside"), std::string::npos) << diff.problem_message;
  }
}

TEST_F(DiffTest, AFolderAgainstARevision) {
  // The work tree holds the last commit: against it, `renamed` is no change at all, also when
  // only a part is compared (the rest of the roots is still read as context).
  for (const std::vector<std::string>& paths :
       {std::vector<std::string>{}, std::vector<std::string>{"models/assembly/stacking"},
        std::vector<std::string>{"models/assembly/stacking/PickBlock.skill"}}) {
    DiffOptions options;
    options.base = repo_->commit.at("renamed");
    options.head = repo_->dir.string();
    options.repository = repo_->dir.string();
    options.paths = paths;
    const DiffResult diff = RunDiff(options);
    ASSERT_TRUE(diff.ok()) << diff.problem_message;
    SCOPED_TRACE(RenderDiffText(diff));
    EXPECT_FALSE(diff.head.revision);
    EXPECT_EQ(diff.base.files, diff.head.files);
    EXPECT_EQ(diff.head.errors, diff.base.errors);
    EXPECT_TRUE(diff.files.empty());
    EXPECT_EQ(diff.Count(FindingState::kNew) + diff.Count(FindingState::kAbsent), 0u);
  }
}

TEST_F(DiffTest, BadVersionsAndConfigurationsAreProblemsNotCrashes) {
  DiffOptions options;
  options.repository = repo_->dir.string();
  options.base = "no-such-branch";
  options.head = repo_->commit.at("typo");
  DiffResult diff = RunDiff(options);
  EXPECT_EQ(diff.problem, DiffProblem::kVersion);
  EXPECT_NE(diff.problem_message.find("`no-such-branch` is neither a folder nor a revision"),
            std::string::npos)
      << diff.problem_message;
  options.base = "/no/such/folder";
  EXPECT_EQ(RunDiff(options).problem, DiffProblem::kVersion);
  options.base = repo_->commit.at("shipped");
  options.config = (repo_->dir / "no-such.toml").string();
  EXPECT_EQ(RunDiff(options).problem, DiffProblem::kConfig);
  std::string pattern = (std::filesystem::temp_directory_path() / "lr-diff-bad-XXXXXX").string();
  ASSERT_NE(mkdtemp(pattern.data()), nullptr);
  const std::filesystem::path bad = std::filesystem::path(pattern) / "bad.toml";
  testing_diff::WriteText(bad, "[diff]\nmax_cycle_time_growth = \"five\"\n");
  options.config = bad.string();
  diff = RunDiff(options);
  EXPECT_EQ(diff.problem, DiffProblem::kConfig);
  EXPECT_NE(diff.problem_message.find("max_cycle_time_growth"), std::string::npos)
      << diff.problem_message;
  std::filesystem::remove_all(pattern);
}

TEST_F(DiffTest, AbsentGitIsAProblemOfItsOwn) {
  // Without git on PATH a folder is still a version; a revision cannot be.
  const std::string path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  ::setenv("PATH", "/no/such/folder", 1);
  DiffOptions options;
  options.repository = repo_->dir.string();
  options.base = "HEAD~1";
  options.head = "HEAD";
  const DiffResult revisions = RunDiff(options);
  options.base = options.head = (repo_->dir / "models/assembly/stacking").string();
  const DiffResult folders = RunDiff(options);
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(revisions.problem, DiffProblem::kNoGit);
  EXPECT_NE(revisions.problem_message.find("cannot be run"), std::string::npos)
      << revisions.problem_message;
  EXPECT_TRUE(folders.ok()) << folders.problem_message;
}

TEST_F(DiffTest, RevisionsAreReadWithoutTouchingTheWorkTree) {
  const std::string git = "git -C " + testing_diff::Quote(repo_->dir.string()) + " ";
  const testing_diff::Shell before =
      testing_diff::Run(git + "status --porcelain --ignored && " + git + "worktree list");
  Diff("shipped", "renamed");
  const testing_diff::Shell after =
      testing_diff::Run(git + "status --porcelain --ignored && " + git + "worktree list");
  EXPECT_EQ(before.out, after.out);
  EXPECT_EQ(testing_diff::Run(git + "stash list").out, "");
}

TEST(ConfigDiff, ThresholdsParse) {
  std::string error;
  auto config =
      ParseConfig("/x/lightrocks.toml",
                  "[diff]\nmax_success_probability_drop = 0.02\nmax_cycle_time_growth = \"5 %\"\n"
                  "max_cycle_time_increase = \"500 ms\"\n[diff.P]\nmax_cycle_time_growth = 0.1\n",
                  error);
  ASSERT_TRUE(config) << error;
  EXPECT_DOUBLE_EQ(*config->diff.max_success_probability_drop, 0.02);
  EXPECT_DOUBLE_EQ(*config->diff.max_cycle_time_growth, 0.05);
  EXPECT_DOUBLE_EQ(*config->diff.max_cycle_time_increase, 0.5);
  EXPECT_DOUBLE_EQ(*config->net_diff.at("P").max_cycle_time_growth, 0.1);
  for (const char* bad :
       {"[diff]\nmax_success_probability_drop = 2\n", "[diff]\nmax_cycle_time_growth = -1\n",
        "[diff]\nmax_cycle_time_increase = \"5 m\"\n",
        "[diff]\nmax_cycle_time_growth = \"x %\"\n"}) {
    EXPECT_FALSE(ParseConfig("/x/lightrocks.toml", bad, error)) << bad;
    EXPECT_EQ(error.find('\n'), std::string::npos);
  }
}

TEST(GitTree, RunProcessFeedsAndReadsLargeStreams) {
  const std::string input(3 << 20, 'x');
  const ProcessResult r = RunProcess({"cat"}, input);
  ASSERT_TRUE(r.started);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.size(), input.size());
  EXPECT_FALSE(RunProcess({"/no/such/program"}).started);
  // A child that reads none of its input ends; this process does not (no SIGPIPE).
  const ProcessResult quick = RunProcess({"true"}, input);
  EXPECT_TRUE(quick.started);
  EXPECT_EQ(quick.exit_code, 0);
}

}  // namespace
}  // namespace lr

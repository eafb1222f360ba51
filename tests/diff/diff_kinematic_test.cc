// `lightrocks diff --workcell` through the library (pipeline/diff_kinematic.h) on the commits of
// kinematic_repo.h: motions known by their process, `--package` folders read from the revision,
// HEAD taking BASE's simulations where the change provably does not reach them (and the result
// that of verifying both versions in full), and expected cycle times from simulated durations.
#include "pipeline/diff_kinematic.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "pipeline/kinematic.h"
#include "reports/diff_report.h"
#include "reports/location.h"
#include "tests/diff/kinematic_repo.h"
#include "tests/missing_tool.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using testing_diff::Repo;

class KinematicDiff : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { repo_ = new Repo(testing_diff::BuildKinematicRepo()); }
  static void TearDownTestSuite() {
    delete repo_;  // the repository stays for the next test process
    repo_ = nullptr;
  }
  void SetUp() override {
    if (!testing_diff::HaveGit()) LR_MISSING_TOOL() << repo_->why;
    ASSERT_TRUE(repo_->ok) << repo_->why;
  }
  static DiffOptions Options(const std::string& from, const std::string& to) {
    DiffOptions options;
    options.base = repo_->commit.at(from);
    options.head = repo_->commit.at(to);
    options.repository = repo_->dir.string();
    options.workcell = testing_diff::kTwinCell;
    return options;
  }
  static VerifyOptions Packages() {
    VerifyOptions verify;
    verify.packages = {{"twin_gripper", (repo_->dir / testing_diff::kGripperPackage).string()}};
    return verify;
  }
  static DiffResult Diff(const std::string& from, const std::string& to, bool reuse = true) {
    return RunKinematicDiff(Options(from, to), Packages(), 2, reuse);
  }
  static Repo* repo_;
};

Repo* KinematicDiff::repo_ = nullptr;

const ProbabilityChange* ExpectedTime(const DiffResult& diff, const std::string& model) {
  for (const ProbabilityChange& p : diff.probabilities) {
    if (p.model == model && p.quantity == ProbabilityChange::Quantity::kExpectedTime) return &p;
  }
  return nullptr;
}

TEST_F(KinematicDiff, MotionsAreKnownByTheirProcess) {
  // TwinA and TwinB are one net under two names; only TwinA's first grasp moved out of reach.
  const DiffResult diff = Diff("base", "twin");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  ASSERT_FALSE(diff.motions.empty());
  bool later_motion = false;
  for (const MotionChange& m : diff.motions) {
    EXPECT_EQ(m.process, "assembly.twins.TwinA") << m.where;
    EXPECT_TRUE(m.where.starts_with("TwinA/first/")) << m.where;
    // After the unreachable grasp, TwinA's lift starts nowhere known; TwinB's, with the same
    // instance path and target, still starts at `graspScrew` and is checked.
    if (m.where == "TwinA/first/pick/lift" && m.from == "?" && m.to == "aboveScrew" &&
        m.before == KinematicVerdict::kOk && m.after == KinematicVerdict::kUnverified) {
      later_motion = true;
    }
  }
  EXPECT_TRUE(later_motion);
  // The counts of each version include its kinematic findings (the new LR601).
  std::size_t head_errors = 0;
  for (const FindingChange& f : diff.findings) {
    if (f.state != FindingState::kAbsent && f.finding.severity == Severity::kError) ++head_errors;
  }
  EXPECT_EQ(diff.head.errors, head_errors);
  EXPECT_EQ(diff.head.errors, diff.base.errors + 1);
  // The change reaches TwinA alone: HEAD simulated it and took every other root from BASE.
  EXPECT_EQ(diff.kinematic_roots.head_simulated, 1u);
  EXPECT_GT(diff.kinematic_roots.head_reused, 0u);
  EXPECT_EQ(diff.kinematic_roots.base_simulated,
            diff.kinematic_roots.head_simulated + diff.kinematic_roots.head_reused);
}

// The kinematic findings (LR6xx) of one version as `lightrocks verify` reports them, verified on
// its own: the revision exported into a folder, its paths, roots and workcell as the diff's.
std::multiset<std::string> VerifiedAlone(const Repo& repo, const std::string& commit,
                                         const std::string& into) {
  fs::create_directories(into);
  testing_diff::Run("git -C " + testing_diff::Quote(repo.dir.string()) + " archive " + commit +
                    " | tar -x -C " + testing_diff::Quote(into));
  std::string error;
  const std::optional<Config> config = ParseConfig(
      into + "/lightrocks.toml", testing_diff::ReadText(into + "/lightrocks.toml"), error);
  if (!config) return {"configuration: " + error};
  KinematicOptions options =
      KinematicOptionsFor(config->roots, config->roots, into + "/" + testing_diff::kTwinCell);
  options.check.exclude = config->exclude;
  options.verify.packages = {{"twin_gripper", into + "/" + testing_diff::kGripperPackage}};
  const KinematicResult k = RunVerification(options);
  std::multiset<std::string> out;
  for (const Diagnostic& d : k.run->diagnostics) {
    if (!Info(d.code).name.starts_with("LR6")) continue;
    const Location at = Locate(k.run->models.sources, d.span);
    out.insert(std::string(Info(d.code).name) + " " +
               fs::path(at.path).lexically_relative(into).generic_string() + ":" +
               std::to_string(at.start.line) + " " + d.message);
  }
  return out;
}

// The same of one side of a diff: HEAD's are the new, updated and unchanged findings; BASE's the
// absent ones, the updated ones as they were and the unchanged ones.
std::multiset<std::string> KinematicFindings(const DiffResult& diff, bool head) {
  std::multiset<std::string> out;
  auto add = [&](const Diagnostic& d) {
    if (!Info(d.code).name.starts_with("LR6")) return;
    const Location at = Locate(diff.sources, d.span);
    out.insert(std::string(Info(d.code).name) + " " + at.path + ":" +
               std::to_string(at.start.line) + " " + d.message);
  };
  for (const FindingChange& f : diff.findings) {
    switch (f.state) {
      case FindingState::kNew:
        if (head) add(f.finding);
        break;
      case FindingState::kAbsent:
        if (!head) add(f.finding);
        break;
      case FindingState::kUpdated:
        add(head ? f.finding : *f.before);
        break;
      case FindingState::kUnchanged:
        add(f.finding);
        break;
    }
  }
  return out;
}

TEST_F(KinematicDiff, TakingBaseResultsOverIsVerifyingBothInFull) {
  // A moved taught pose (the workcell's text changed, not the cell) is taken over too.
  const DiffResult moved = Diff("twin", "moved", true);
  ASSERT_TRUE(moved.ok()) << moved.problem_message;
  EXPECT_GT(moved.kinematic_roots.head_reused, 0u);
  EXPECT_EQ(RenderDiffJson(moved), RenderDiffJson(Diff("twin", "moved", false)));
  const DiffResult reused = Diff("base", "twin", true);
  const DiffResult full = Diff("base", "twin", false);
  ASSERT_TRUE(reused.ok()) << reused.problem_message;
  ASSERT_TRUE(full.ok()) << full.problem_message;
  EXPECT_GT(reused.kinematic_roots.head_reused, 0u);
  EXPECT_EQ(full.kinematic_roots.head_reused, 0u);
  EXPECT_EQ(full.kinematic_roots.head_simulated, reused.kinematic_roots.base_simulated);
  // Every list of the report, findings and their fingerprints included.
  EXPECT_EQ(RenderDiffJson(reused), RenderDiffJson(full));
  // And each side's kinematic findings are those of `verify` on that version alone.
  std::string pattern = (fs::temp_directory_path() / "lr-diff-alone-XXXXXX").string();
  ASSERT_NE(mkdtemp(pattern.data()), nullptr);
  const auto base_alone = VerifiedAlone(*repo_, repo_->commit.at("base"), pattern + "/base");
  const auto head_alone = VerifiedAlone(*repo_, repo_->commit.at("twin"), pattern + "/head");
  std::error_code ec;
  fs::remove_all(pattern, ec);
  EXPECT_FALSE(head_alone.empty());
  EXPECT_NE(base_alone, head_alone);  // the unreachable grasp of TwinA
  EXPECT_EQ(KinematicFindings(reused, false), base_alone);
  EXPECT_EQ(KinematicFindings(reused, true), head_alone);
}

TEST_F(KinematicDiff, MovedPoseLengthensTheCycleAndCrossesTheGate) {
  const DiffResult diff = Diff("twin", "moved");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  // TwinB did not change; its motions to and from `aboveScrew` are longer (simulated durations).
  const ProbabilityChange* time = ExpectedTime(diff, "assembly.twins.TwinB");
  ASSERT_NE(time, nullptr);
  EXPECT_GT(time->after, time->before + 0.1);
  EXPECT_EQ(time->crossed, ProbabilityChange::Gate::kTimeIncrease);
  EXPECT_DOUBLE_EQ(time->limit, 0.1);
  EXPECT_TRUE(diff.failed());
  // Without the workcell the declared durations do not see the pose at all.
  DiffOptions plain = Options("twin", "moved");
  plain.workcell.clear();
  const DiffResult declared = RunDiff(plain);
  ASSERT_TRUE(declared.ok()) << declared.problem_message;
  EXPECT_EQ(ExpectedTime(declared, "assembly.twins.TwinB"), nullptr);
}

TEST_F(KinematicDiff, PackageFoldersOfARevisionAreTheRevisions) {
  // The work tree has the long finger (`mesh`); `moved` must be verified with its short one.
  const DiffResult diff = Diff("moved", "mesh");
  ASSERT_TRUE(diff.ok()) << diff.problem_message;
  SCOPED_TRACE(RenderDiffText(diff));
  std::map<std::string, std::pair<KinematicVerdict, KinematicVerdict>> poses;
  for (const PoseChange& p : diff.poses) poses[p.pose] = {p.before, p.after};
  ASSERT_TRUE(poses.contains("graspScrew"));
  EXPECT_EQ(poses["graspScrew"].first, KinematicVerdict::kOk);
  EXPECT_EQ(poses["graspScrew"].second, KinematicVerdict::kCollides);
  // A changed file the cell reads changes every net's verification: nothing is taken over.
  EXPECT_EQ(diff.kinematic_roots.head_reused, 0u);
  // The same commit against itself (the package read from the revision twice) is no change.
  const DiffResult same = Diff("moved", "moved");
  ASSERT_TRUE(same.ok()) << same.problem_message;
  EXPECT_TRUE(same.poses.empty());
  EXPECT_TRUE(same.motions.empty());
}

TEST_F(KinematicDiff, BadWorkcellsAndPathsAreProblems) {
  DiffOptions options = Options("base", "twin");
  options.workcell = "models/cells/NoSuch.workcell";
  DiffResult diff = RunKinematicDiff(options, Packages());
  EXPECT_EQ(diff.problem, DiffProblem::kIo);
  EXPECT_NE(diff.problem_message.find("is in neither"), std::string::npos) << diff.problem_message;
  options = Options("base", "twin");
  options.paths = {"../../outside"};
  diff = RunKinematicDiff(options, Packages());
  EXPECT_EQ(diff.problem, DiffProblem::kIo);
  EXPECT_NE(diff.problem_message.find("lies outside"), std::string::npos) << diff.problem_message;
}

TEST_F(KinematicDiff, TheWorkTreeIsNotTouched) {
  const std::string git = "git -C " + testing_diff::Quote(repo_->dir.string()) + " ";
  const auto state = [&] {
    return testing_diff::Run(git + "status --porcelain --ignored && " + git +
                             "worktree list && " + git + "stash list")
        .out;
  };
  const std::string before = state();
  Diff("base", "mesh");
  EXPECT_EQ(state(), before);
}

}  // namespace
}  // namespace lr

// The verification (pipeline/kinematic.h, what `lightrocks verify` runs) gives the same bytes
// for the same inputs: detours are searched with OMPL seeded from each query and bounded by
// iterations, never by time, so neither the machine's load nor the queries asked before change
// a finding (docs/verification.md, How). And a taught pose is solved once per start.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <sstream>
#include <thread>
#include <vector>

#include "pipeline/check.h"
#include "pipeline/kinematic.h"
#include "reports/json_report.h"
#include "reports/kinematic_tables.h"
#include "reports/text_report.h"
#include "verification/verify.h"

namespace lr {
namespace {

const std::string kSource = LR_SOURCE_DIR;

struct Rendered {
  std::size_t errors = 0;
  std::string text;  // the findings and tables as `--format text` writes them
  std::string json;  // the findings as `--format json` writes them
};

Rendered Verify(const std::string& workcell, const std::string& models) {
  const KinematicResult k = RunVerification(
      KinematicOptionsFor({kSource + "/" + models}, {kSource + "/models"}, kSource + "/" + workcell));
  const CheckRun& run = *k.run;
  Rendered rendered;
  rendered.errors = run.error_count();
  rendered.text = RenderText(run.diagnostics, run.models.sources) + RenderVerifyTables(k.report) +
                  RenderSimulationTable(k.simulations);
  rendered.json = RenderJson(run.diagnostics, run.models.sources, run.requested_files);
  return rendered;
}

// Every core busy with arithmetic for as long as it lives (at least two threads, so that the
// run competes for a core even on a machine that reports one).
class CpuHog {
 public:
  CpuHog() {
    const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
    for (unsigned t = 0; t < threads; ++t) {
      threads_.emplace_back([this, t] {
        std::uint64_t x = t;
        while (!stop_.load(std::memory_order_relaxed)) {
          for (int i = 0; i < 4096; ++i) x = x * 6364136223846793005ull + 1442695040888963407ull;
          sink_.fetch_xor(x, std::memory_order_relaxed);
        }
      });
    }
  }
  ~CpuHog() {
    stop_ = true;
    for (std::thread& thread : threads_) thread.join();
  }
  CpuHog(const CpuHog&) = delete;
  CpuHog& operator=(const CpuHog&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sink_{0};
  std::vector<std::thread> threads_;
};

// Two cells whose motions need detours: a PTP through a post (the robot holds nothing) and the
// held screw against a cable bridge (twice, on two paths). The first run also precedes the
// second in this process, so process-wide generator state would show as well.
TEST(VerifyDeterminism, DetourFindingsAreByteIdenticalUnderFullCpuLoad) {
  const std::pair<const char*, const char*> cases[] = {
      {"models/examples/faulty/cells/FaultyCell.workcell",
       "models/examples/faulty/motions/Sweep.skill"},
      {"models/examples/faulty/crosslayer/cells/ScrewCellLowBar.workcell",
       "models/assembly/screwing"},
  };
  for (const auto& [cell, models] : cases) {
    const Rendered quiet = Verify(cell, models);
    // The detours are part of what is compared.
    ASSERT_NE(quiet.text.find("error[LR603]"), std::string::npos) << cell << "\n" << quiet.text;
    ASSERT_NE(quiet.text.find("help: a collision-free route exists via joints ("),
              std::string::npos)
        << cell << "\n" << quiet.text;
    ASSERT_NE(quiet.json.find("\"LR603\""), std::string::npos) << cell << "\n" << quiet.json;
    Rendered loaded;
    {
      CpuHog hog;
      loaded = Verify(cell, models);
    }
    EXPECT_EQ(loaded.errors, quiet.errors) << cell;
    EXPECT_EQ(loaded.text, quiet.text) << cell;
    EXPECT_EQ(loaded.json, quiet.json) << cell;
  }
}

// The cell of `workcell`, built from the shipped models.
class Cell {
 public:
  explicit Cell(const std::string& workcell) {
    run_ = RunCheck(CheckOptionsFor({kSource + "/" + workcell}, {kSource + "/models"},
                                    kSource + "/" + workcell));
    if (const ModelSymbol* model = FindWorkcell(*run_, kSource + "/" + workcell)) {
      cell_ = BuildKinematicCell(*run_->program, *model, run_->models.sources, sink_, {});
    }
  }
  bool ready() const { return cell_ != nullptr && cell_->usable(); }
  KinematicCell& operator*() { return *cell_; }
  KinematicCell* operator->() { return cell_.get(); }

 private:
  DiagnosticSink sink_;
  std::unique_ptr<CheckRun> run_;
  std::unique_ptr<KinematicCell> cell_;
};

// Order independence: the detour of one motion is the same whether it is the first query of a
// fresh cell, asked again after others, or asked last in a second cell that saw the others in
// reverse order.
TEST(VerifyDeterminism, ADetourDoesNotDependOnTheQueriesBeforeIt) {
  Cell cell("models/examples/faulty/cells/FaultyCell.workcell");
  ASSERT_TRUE(cell.ready());
  const ObjectLayout layout = cell->InitialLayout();
  ASSERT_TRUE(cell->home().has_value());
  const Joints home = *cell->home();
  const KinematicCell::PoseSolution left = cell->Solve("left", home, layout);
  ASSERT_TRUE(left.reachable && left.collision_free);
  const KinematicCell::PoseSolution right = cell->Solve("right", left.q, layout);
  ASSERT_TRUE(right.reachable && right.collision_free);
  const KinematicCell::PoseSolution over = cell->Solve("overBase", right.q, layout);
  ASSERT_TRUE(over.reachable && over.collision_free);
  ASSERT_EQ(cell->Ptp(left.q, right.q, layout).verdict, MotionResult::Verdict::kCollides);

  const auto first = cell->Detour(left.q, right.q, layout);
  ASSERT_TRUE(first.has_value());
  ASSERT_FALSE(first->empty());
  const auto back = cell->Detour(right.q, left.q, layout);
  ASSERT_TRUE(back.has_value());
  cell->Detour(home, over.q, layout);
  const auto again = cell->Detour(left.q, right.q, layout);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*again, *first);

  Cell second("models/examples/faulty/cells/FaultyCell.workcell");
  ASSERT_TRUE(second.ready());
  second->Detour(home, over.q, layout);
  EXPECT_EQ(second->Detour(right.q, left.q, layout), back);
  EXPECT_EQ(second->Detour(left.q, right.q, layout), first);
}

// A taught pose is solved once per starting configuration (and object layout): the pose table,
// the simulation's first motion from `home` and its joint-margin check at the end of that motion
// ask the same question, and the cell answers it once.
TEST(VerifyPoseSolutions, APoseIsSolvedOncePerStart) {
  KinematicResult k = RunVerification(KinematicOptionsFor(
      {kSource + "/models/assembly/screwing"}, {kSource + "/models"},
      kSource + "/models/cells/ScrewCell.workcell"));
  ASSERT_TRUE(k.ok()) << k.problem_message;
  ASSERT_TRUE(k.cell != nullptr && k.cell->usable());
  KinematicCell& cell = *k.cell;
  const KinematicCell::SolveStats after_run = cell.solve_stats();
  // ScrewAssembly moves from `home` to `aboveScrew` first: that motion's target and the pose
  // table's row of `aboveScrew` are one solve.
  EXPECT_GT(after_run.solved, 0u);
  EXPECT_GE(after_run.reused, 2u) << after_run.solved << " solved";

  const Joints home = *cell.home();
  const ObjectLayout layout = cell.InitialLayout();
  const std::optional<PoseId> above = cell.FindPose("aboveScrew");
  ASSERT_TRUE(above.has_value());
  const KinematicCell::PoseSolution again = cell.Solve(*above, home, layout);
  EXPECT_EQ(cell.solve_stats().solved, after_run.solved);
  EXPECT_EQ(cell.solve_stats().reused, after_run.reused + 1);
  // The same answer as the pose table's.
  const auto row = std::find_if(k.report.poses.begin(), k.report.poses.end(),
                                [](const PoseRow& r) { return r.pose == "aboveScrew"; });
  ASSERT_NE(row, k.report.poses.end());
  EXPECT_EQ(again.q, row->q);
  // Another start is another question; asked twice, it is solved once.
  const KinematicCell::PoseSolution from_above = cell.Solve(*above, again.q, layout);
  EXPECT_EQ(cell.solve_stats().solved, after_run.solved + 1);
  EXPECT_EQ(cell.Solve(*above, again.q, layout).q, from_above.q);
  EXPECT_EQ(cell.solve_stats().solved, after_run.solved + 1);
  // So is another layout: the screw held in the gripper (a collision-free solution is preferred
  // with what the tool holds).
  ObjectLayout holding = layout;
  holding.held = 0;
  cell.Solve(*above, home, holding);
  EXPECT_EQ(cell.solve_stats().solved, after_run.solved + 2);
}

}  // namespace
}  // namespace lr
